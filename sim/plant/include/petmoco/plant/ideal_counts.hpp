// SPDX-License-Identifier: MIT
// The counts of ideal string encoders at rest at a helmet pose: the plant's count model without
// its dynamics (no drum phase, no edge timing), for unit tests of the host's encoder interface.
// The lock-step lab's plant (plant::StringLines behind the firmware) is the full model.
#pragma once

#include <cmath>
#include <cstdint>

#include "petmoco/control/io.hpp"
#include "petmoco/kin/string_platform.hpp"

namespace petmoco::plant {

/// An EncoderSample at t_ns: each string's IK length as counts relative to its offset, rounded
/// to whole counts (an encoder whose zero sits mid-count), rates not valid.
inline control::EncoderSample idealSample(const kin::StringPlatform& platform,
                                          const kin::Pose& T_ring_helmet, std::int64_t t_ns) {
  control::EncoderSample s;
  s.t_ns = t_ns;
  const kin::Vector6 c = platform.countsFromLengths(platform.lengths(T_ring_helmet));
  for (int i = 0; i < kin::kNumStrings; ++i) {
    s.counts[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(std::lround(c[i]));
  }
  return s;
}

}  // namespace petmoco::plant
