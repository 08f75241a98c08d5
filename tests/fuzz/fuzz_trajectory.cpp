// SPDX-License-Identifier: MIT
// Fuzz target: the head-trajectory CSV reader. An accepted file has a positive rate, increasing
// times and finite values; the error is a petmoco::Error.
#include <cmath>
#include <cstdlib>

#include "fuzz_target.hpp"
#include "petmoco/error.hpp"
#include "petmoco/motion/trajectory.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = petmoco::fuzz::writeScratch(data, size, ".csv");
  try {
    const petmoco::motion::Trajectory t = petmoco::motion::readTrajectoryCsv(path);
    if (!(t.rate_hz > 0.0) || !std::isfinite(t.rate_hz) || t.samples.size() < 2) std::abort();
    for (std::size_t i = 0; i < t.samples.size(); ++i) {
      const auto& s = t.samples[i];
      if (!std::isfinite(s.t) || (i > 0 && !(s.t > t.samples[i - 1].t))) std::abort();
      for (std::size_t a = 0; a < 6; ++a) {
        if (!std::isfinite(s.pose[a]) || !std::isfinite(s.velocity[a]) ||
            !std::isfinite(s.acceleration[a])) {
          std::abort();
        }
      }
    }
  } catch (const petmoco::Error&) {
  }
  return 0;
}
