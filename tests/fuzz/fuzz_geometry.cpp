// SPDX-License-Identifier: MIT
// Fuzz target: the string-platform geometry file. An accepted geometry round-trips exactly
// through its config text and yields finite lengths and a finite Jacobian at the nominal pose.
#include <cstdlib>
#include <string>

#include "fuzz_target.hpp"
#include "petmoco/error.hpp"
#include "petmoco/kin/string_platform.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const petmoco::kin::StringPlatform p = petmoco::kin::StringPlatform::parse(text, "fuzz.cfg");
    const petmoco::kin::StringPlatform q =
        petmoco::kin::StringPlatform::parse(p.toConfigText(), "roundtrip.cfg");
    if (q.ringPoints() != p.ringPoints() || q.helmetPoints() != p.helmetPoints() ||
        q.offsets() != p.offsets() || q.countsPerMm() != p.countsPerMm()) {
      std::abort();
    }
    const petmoco::kin::Pose nominal = petmoco::kin::Pose::identity();
    if (!p.lengths(nominal).allFinite() || !p.jacobian(nominal).allFinite()) std::abort();
  } catch (const petmoco::Error&) {
  }
  return 0;
}
