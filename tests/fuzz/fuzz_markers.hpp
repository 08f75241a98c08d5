// SPDX-License-Identifier: MIT
// The check the marker-file fuzz targets share (C3D, TRC, marker CSV): a reader's result is
// consistent (one sample per frame and marker, finite valid samples, a positive finite rate), or
// its error is a petmoco::Error. Anything else aborts, which the fuzzer reports.
#pragma once

#include <cmath>
#include <cstdlib>
#include <string>

#include "fuzz_target.hpp"
#include "petmoco/error.hpp"
#include "petmoco/motion/markers.hpp"

namespace petmoco::fuzz {

/// Writes the input to a scratch file named with `extension` and reads it with `read(path)`.
template <typename Reader>
int fuzzMarkerReader(const std::uint8_t* data, std::size_t size, const char* extension,
                     Reader read) {
  const std::string path = writeScratch(data, size, extension);
  try {
    const motion::MarkerData d = read(path);
    if (d.xyz.size() != d.frames * d.markerCount() || d.valid.size() != d.xyz.size()) std::abort();
    for (std::size_t i = 0; i < d.xyz.size(); ++i) {
      if (d.valid[i] != 0 && !d.xyz[i].allFinite()) std::abort();
    }
    if (!(d.rate_hz > 0.0) || !std::isfinite(d.rate_hz)) std::abort();
  } catch (const Error&) {
  }
  return 0;
}

}  // namespace petmoco::fuzz
