// SPDX-License-Identifier: MIT
// Fuzz target: the C3D reader. A result is consistent, or the error is a petmoco::Error
// (fuzz_markers.hpp).
#include "fuzz_markers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return petmoco::fuzz::fuzzMarkerReader(
      data, size, ".c3d", [](const std::string& path) { return petmoco::motion::readC3d(path); });
}
