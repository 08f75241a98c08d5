// SPDX-License-Identifier: MIT
// Forward kinematics of the string platform: Newton on SE(3) with the analytic Jacobian.
#pragma once

#include <limits>

#include "petmoco/kin/string_platform.hpp"

namespace petmoco::kin {

/// Characteristic length (mm) that scales the rotation columns of J for conditioning: a rotation
/// of 1 rad counts like a translation of 100 mm (docs/kinematics.md).
inline constexpr double kCharacteristicLengthMm = 100.0;

/// Outcome of a forward-kinematics solve. Only kConverged is a pose to use without comment.
enum class FkStatus {
  kConverged,     ///< max |l(x) - l_meas| < tolerance, well conditioned, plausible.
  kNotConverged,  ///< Iteration cap reached (or a non-finite value appeared); pose is the last
                  ///< iterate.
  kNearSingular,  ///< Converged, but cond(J scaled) exceeded the limit at the solution.
  kImplausible,   ///< Converged to a pose that cannot be physical (mirror branch or a jump).
};

/// Human-readable name of a status ("converged", ...).
const char* toString(FkStatus status) noexcept;

/// Solver settings. Defaults: docs/kinematics.md.
struct FkOptions {
  int max_iterations = 10;  ///< Newton iteration cap.
  /// Converged when max_i |l_i(x) - l_meas_i| < this. 1e-10 mm keeps the pose error
  /// (about |J^-1| times the residual) below 1e-9 mm; Newton's quadratic convergence makes the
  /// tight value cost at most one extra iteration over the 1e-6 mm of reference 2.3.
  double tolerance_mm = 1e-10;
  /// Near-singular limit. The result is kNearSingular when cond(J scaled) at the solution
  /// exceeds it; a step is damped least squares when the LU pivots of J scaled differ by more
  /// than this factor (a cheap per-iteration proxy). The envelope of the proposed geometry
  /// stays below 6.7 (docs/kinematics.md).
  double max_condition = 30.0;
  /// Damped least-squares step (Js^T Js + lambda^2 I) delta = -Js^T f with
  /// lambda^2 = damping_per_mm * |f|_2 (Yamashita-Fukushima): damping fades as the residual
  /// shrinks, so the fallback still converges superlinearly where J has full rank.
  double damping_per_mm = 0.01;
  /// Compute FkResult::condition (exact 2-norm, ~0.45 us, about 40 % of a warm solve).
  /// When false, condition is NaN and kNearSingular comes from the LU pivot ratio alone.
  bool compute_condition = true;
  bool check_plausibility = true;  ///< Reject mirror branches (u_i.z >= 0 or helmet above ring).
  /// Largest accepted distance (mm) and rotation angle (deg) between the initial guess and the
  /// solution; streaming callers set them from the sample period and the head speed limits
  /// (0.35 m/s and 70 deg/s). Infinite by default (a cold start may be far from nominal).
  double max_step_mm = std::numeric_limits<double>::infinity();
  double max_step_deg = std::numeric_limits<double>::infinity();
};

/// Result of a forward-kinematics solve.
struct FkResult {
  FkStatus status = FkStatus::kNotConverged;
  int iterations = 0;        ///< Newton updates applied.
  double residual_mm = 0.0;  ///< max_i |l_i(pose) - l_meas_i| at the returned pose.
  double condition = 0.0;    ///< 2-norm condition number of J scaled at the returned pose
                             ///< (NaN if FkOptions::compute_condition is false).
  bool damped = false;       ///< At least one step used damped least squares.
  Pose T_ring_helmet;        ///< The solution (or the last iterate if not converged).
};

/// Forward kinematics: the helmet pose whose string lengths equal `lengths_mm`, by Newton's method
/// from `guess` (warm start: the previous pose; cold start: the nominal pose). Each step solves
/// J delta = -(l(x) - l_meas) with a fixed-size LU and updates t += delta_v,
/// R <- exp([delta_omega]x) R. If cond(J scaled) > max_condition the step is damped least squares
/// instead. Allocation-free, never throws.
FkResult solveForwardKinematics(const StringPlatform& platform, const Vector6& lengths_mm,
                                const Pose& guess, const FkOptions& options = {}) noexcept;

/// 2-norm condition number of J with its rotation columns divided by kCharacteristicLengthMm
/// (infinite if J is singular). About 0.4 us; allocation-free.
double scaledCondition(const Matrix6& jacobian) noexcept;

namespace detail {
/// Diagonal d and sub-diagonal e of a tridiagonal matrix similar to the symmetric matrix a.
void tridiagonalize(Matrix6 a, Vector6& d, Eigen::Matrix<double, 5, 1>& e) noexcept;
/// Smallest and largest eigenvalue of the symmetric tridiagonal matrix with diagonal d and
/// sub-diagonal e (Laguerre iteration from the Gershgorin bounds).
void extremeEigenvalues(const Vector6& d, const Eigen::Matrix<double, 5, 1>& e, double& smallest,
                        double& largest) noexcept;
}  // namespace detail

/// Streaming forward kinematics: warm-starts every solve from the last accepted pose and keeps
/// that pose when a solve is not kConverged (the caller sees the status and decides).
class ForwardKinematicsTracker {
 public:
  /// `platform` must outlive the tracker. Starts from the nominal (identity) pose.
  explicit ForwardKinematicsTracker(const StringPlatform& platform, const FkOptions& options = {},
                                    const Pose& initial = Pose::identity()) noexcept
      : platform_(&platform), options_(options), last_(initial) {}

  /// One sample: solve from the last accepted pose.
  FkResult update(const Vector6& lengths_mm) noexcept;
  /// Restart from a given pose (e.g. after a cold-start solve from nominal).
  void reset(const Pose& pose) noexcept { last_ = pose; }
  const Pose& lastAccepted() const noexcept { return last_; }

 private:
  static constexpr int kNormalizeEvery = 1024;
  const StringPlatform* platform_;
  FkOptions options_;
  Pose last_;
  int updates_since_normalize_ = 0;
};

}  // namespace petmoco::kin
