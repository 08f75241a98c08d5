// SPDX-License-Identifier: MIT
// Fuzz target: the C3D reader. A result is consistent, or the error is a petmoco::Error.
#include <cmath>
#include <cstdlib>

#include "fuzz_target.hpp"
#include "petmoco/error.hpp"
#include "petmoco/motion/markers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = petmoco::fuzz::writeScratch(data, size, ".c3d");
  try {
    const petmoco::motion::MarkerData d = petmoco::motion::readC3d(path);
    if (d.xyz.size() != d.frames * d.markerCount() || d.valid.size() != d.xyz.size()) std::abort();
    for (std::size_t i = 0; i < d.xyz.size(); ++i) {
      if (d.valid[i] != 0 && !d.xyz[i].allFinite()) std::abort();
    }
    if (!(d.rate_hz > 0.0) || !std::isfinite(d.rate_hz)) std::abort();
  } catch (const petmoco::Error&) {
  }
  return 0;
}
