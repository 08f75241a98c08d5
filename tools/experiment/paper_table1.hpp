// SPDX-License-Identifier: MIT
// The paper's Table 1 (the head trajectory the UR3 replayed): mean and SD of displacement,
// velocity and acceleration per axis, desired (D) and measured (M), from t = 1 s; mm, mm/s,
// mm/s^2, deg for the rotations. Used by replay (the table beside this run's) and coarse (the
// input's speed, to compare tracking errors on inputs of different speed).
#pragma once

#include <cmath>

namespace petmoco::experiment {

struct PaperRow {
  const char* axis;
  double d[6];  ///< displacement mean, SD; velocity mean, SD; acceleration mean, SD
  double m[6];
};

inline constexpr PaperRow kTable1[6] = {
    {"X", {-15.0, 20.2, -6.72, 141, 45.5, 815}, {-15.6, 20.2, -8.90, 130, -0.99, 705}},
    {"Y", {-6.14, 32.4, -2.39, 69.5, 12.7, 439}, {-4.36, 43.1, -1.41, 67.5, 10.9, 493}},
    {"Z", {16.6, 8.33, 3.08, 78.3, -18.3, 767}, {15.8, 9.27, 3.58, 76.8, -7.73, 844}},
    {"Roll", {1.78, 2.76, 0.51, 13.1, -2.59, 116}, {1.63, 2.84, 0.39, 12.8, 1.94, 150}},
    {"Pitch", {-1.31, 1.71, -0.27, 10.57, 3.70, 138}, {-1.28, 1.85, -0.72, 9.72, 0.40, 202}},
    {"Yaw", {0.53, 1.62, 0.25, 8.52, -1.82, 103}, {0.54, 1.67, 0.44, 8.97, 1.30, 171}},
};

/// The RMS of the desired velocity vector over the axes [first, last] (mean^2 + SD^2 summed:
/// Table 1's SDs are of the same samples as its means).
inline double paperRmsVelocity(int first, int last) {
  double sum = 0.0;
  for (int k = first; k <= last; ++k) {
    sum += kTable1[k].d[2] * kTable1[k].d[2] + kTable1[k].d[3] * kTable1[k].d[3];
  }
  return std::sqrt(sum);
}

}  // namespace petmoco::experiment
