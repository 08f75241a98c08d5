// SPDX-License-Identifier: MIT
// Kinematic calibration: attachment points and length offsets from poses with known truth.
#pragma once

#include <array>
#include <limits>
#include <vector>

#include "petmoco/kin/string_platform.hpp"

namespace petmoco::kin {

/// One calibration pose: the true helmet pose in the ring frame (e.g. measured by the robots)
/// and the six encoder counts read there.
struct CalibrationSample {
  Pose T_ring_helmet;
  Counts counts{};
};

/// Settings of calibrate().
struct CalibrationOptions {
  int max_iterations = 50;           ///< Levenberg-Marquardt iterations per string.
  double step_tolerance_mm = 1e-10;  ///< Stop when the parameter step is smaller than this.
  /// Optional prior: each parameter is pulled towards its initial value with this standard
  /// deviation (mm). Infinite (off) by default; set it when the poses excite a direction weakly.
  double prior_sigma_mm = std::numeric_limits<double>::infinity();
};

/// Per-string estimate quality. Parameter order in the covariance: bx, by, bz, px, py, pz, offset.
struct StringCalibration {
  Eigen::Vector3d b_sigma_mm = Eigen::Vector3d::Zero();  ///< Standard deviation of b_i.
  Eigen::Vector3d p_sigma_mm = Eigen::Vector3d::Zero();  ///< Standard deviation of p_i.
  double offset_sigma_mm = 0.0;                          ///< Standard deviation of offset_i.
  Eigen::Matrix<double, 7, 7> covariance = Eigen::Matrix<double, 7, 7>::Zero();  ///< mm^2.
  double rms_residual_mm = 0.0;  ///< RMS of this string's length residuals.
  double condition = 0.0;        ///< Condition number of this string's 7-column Jacobian.
  int iterations = 0;
  bool converged = false;
};

/// Result of calibrate().
struct CalibrationResult {
  StringPlatform platform;       ///< The identified geometry (counts/mm kept from the input).
  double rms_residual_mm = 0.0;  ///< RMS length residual over all samples and strings.
  double max_residual_mm = 0.0;  ///< Largest |residual|.
  double noise_sigma_mm = 0.0;   ///< Pooled residual standard deviation (dof-corrected).
  bool converged = false;        ///< Every string converged.
  std::array<StringCalibration, kNumStrings> strings{};
};

/// Identifies the six ring points b_i, helmet points p_i and offsets by least squares
/// (Levenberg-Marquardt) on r_ij = |t_j + R_j p_i - b_i| - (offset_i + counts_ij /
/// counts_per_mm_i), starting from `initial`. Because the truth poses are given in the ring and
/// helmet frames, those frames are fixed by the measurement and there is no gauge freedom: all 42
/// parameters are identifiable when the poses excite translation and rotation (docs/kinematics.md,
/// Calibration). The strings decouple, so each is a 7-parameter problem. Covariance = s^2 (J^T
/// J)^-1 with s the pooled residual standard deviation. @throws petmoco::ConfigError with fewer
/// than 8 samples or when the identified geometry is invalid.
CalibrationResult calibrate(const StringPlatform& initial,
                            const std::vector<CalibrationSample>& samples,
                            const CalibrationOptions& options = {});

}  // namespace petmoco::kin
