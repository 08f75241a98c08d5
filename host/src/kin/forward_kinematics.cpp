// SPDX-License-Identifier: MIT
// Forward kinematics: Newton with the analytic Jacobian, exp-map rotation update, DLS fallback.
#include "petmoco/kin/forward_kinematics.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

namespace petmoco::kin {
namespace {

constexpr double kPi = 3.14159265358979323846;

Matrix6 scaleRotationColumns(const Matrix6& jacobian) noexcept {
  Matrix6 js = jacobian;
  js.rightCols<3>() /= kCharacteristicLengthMm;
  return js;
}

double rotationAngleRad(const Eigen::Matrix3d& R) noexcept {
  const double c = std::clamp((R.trace() - 1.0) * 0.5, -1.0, 1.0);
  return std::acos(c);
}

}  // namespace

const char* toString(FkStatus status) noexcept {
  switch (status) {
    case FkStatus::kConverged:
      return "converged";
    case FkStatus::kNotConverged:
      return "not converged";
    case FkStatus::kNearSingular:
      return "near singular";
    case FkStatus::kImplausible:
      return "implausible";
  }
  return "unknown";
}

double scaledCondition(const Matrix6& jacobian) noexcept {
  const Matrix6 js = scaleRotationColumns(jacobian);
  // Eigenvalues of Js^T Js are the squared singular values of Js.
  const Eigen::SelfAdjointEigenSolver<Matrix6> eig(js.transpose() * js, Eigen::EigenvaluesOnly);
  const double smallest = eig.eigenvalues()(0);
  const double largest = eig.eigenvalues()(5);
  if (!(smallest > 0.0)) return std::numeric_limits<double>::infinity();
  return std::sqrt(largest / smallest);
}

FkResult solveForwardKinematics(const StringPlatform& platform, const Vector6& lengths_mm,
                                const Pose& guess, const FkOptions& options) noexcept {
  FkResult result;
  Pose& x = result.T_ring_helmet;
  x = guess;
  Vector6 l;
  Matrix6 j;
  Eigen::PartialPivLU<Matrix6> lu;
  bool converged = false;
  for (int iteration = 0;; ++iteration) {
    platform.lengthsAndJacobian(x, l, j);
    const Vector6 f = l - lengths_mm;
    result.residual_mm = f.cwiseAbs().maxCoeff();
    if (!std::isfinite(result.residual_mm)) break;
    if (result.residual_mm < options.tolerance_mm) {
      converged = true;
      break;
    }
    if (iteration >= options.max_iterations) break;

    // Solve in scaled coordinates: J delta = Js (S^-1 delta) with S = diag(1,1,1,1/L,1/L,1/L).
    const Matrix6 js = scaleRotationColumns(j);
    lu.compute(js);
    Vector6 step_scaled;
    // The cheap LU 1-norm estimate picks the step; the reported figure is the exact 2-norm.
    if (lu.rcond() * options.max_condition < 1.0) {
      Matrix6 normal = js.transpose() * js;
      normal.diagonal().array() += options.damping_per_mm * f.norm();
      step_scaled = -Eigen::LLT<Matrix6>(normal).solve(js.transpose() * f);
      result.damped = true;
    } else {
      step_scaled = -lu.solve(f);
    }
    x.translation_mm += step_scaled.head<3>();
    x.rotation = expSo3(step_scaled.tail<3>() / kCharacteristicLengthMm) * x.rotation;
    ++result.iterations;
  }
  // j and l now belong to the returned pose.
  result.condition = scaledCondition(j);

  if (!converged) {
    result.status = FkStatus::kNotConverged;
    return result;
  }
  if (options.check_plausibility) {
    // Every string must descend from its ring exit point (u_i.z < 0), and the helmet origin
    // must lie below the encoder plane; this rejects the mirror assembly mode.
    const double lowest_exit_z = platform.ringPoints().row(2).minCoeff();
    bool plausible = j.col(2).maxCoeff() < 0.0 && x.translation_mm.z() < lowest_exit_z;
    if (std::isfinite(options.max_step_mm)) {
      plausible =
          plausible && (x.translation_mm - guess.translation_mm).norm() <= options.max_step_mm;
    }
    if (std::isfinite(options.max_step_deg)) {
      const double angle_deg =
          rotationAngleRad(x.rotation * guess.rotation.transpose()) * 180.0 / kPi;
      plausible = plausible && angle_deg <= options.max_step_deg;
    }
    if (!plausible) {
      result.status = FkStatus::kImplausible;
      return result;
    }
  }
  result.status =
      result.condition > options.max_condition ? FkStatus::kNearSingular : FkStatus::kConverged;
  return result;
}

FkResult ForwardKinematicsTracker::update(const Vector6& lengths_mm) noexcept {
  FkResult result = solveForwardKinematics(*platform_, lengths_mm, last_, options_);
  if (result.status == FkStatus::kConverged) {
    last_ = result.T_ring_helmet;
    // Keep R orthonormal over long runs (rounding in repeated exp-map products).
    if (++updates_since_normalize_ >= kNormalizeEvery) {
      updates_since_normalize_ = 0;
      last_.rotation = Eigen::Quaterniond(last_.rotation).normalized().toRotationMatrix();
    }
  }
  return result;
}

}  // namespace petmoco::kin
