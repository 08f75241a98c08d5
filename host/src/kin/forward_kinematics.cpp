// SPDX-License-Identifier: MIT
// Forward kinematics: Newton with the analytic Jacobian, exp-map rotation update, DLS fallback.
#include "petmoco/kin/forward_kinematics.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <array>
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
  // cond_2(Js) = sqrt(lambda_max / lambda_min) of A = Js^T Js. A general 6x6 eigensolver costs
  // ~1.5 us; instead reduce A to tridiagonal form and find only the two extreme eigenvalues with
  // Laguerre's method on the characteristic polynomial.
  const Matrix6 js = scaleRotationColumns(jacobian);
  const Matrix6 a = js.transpose() * js;
  if (!a.allFinite()) return std::numeric_limits<double>::infinity();
  Vector6 d;
  Eigen::Matrix<double, 5, 1> e;
  detail::tridiagonalize(a, d, e);
  double smallest = 0.0;
  double largest = 0.0;
  detail::extremeEigenvalues(d, e, smallest, largest);
  if (!(smallest > 0.0)) return std::numeric_limits<double>::infinity();
  return std::sqrt(largest / smallest);
}

namespace detail {

namespace {

/// Householder step K of the symmetric tridiagonal reduction (Golub & Van Loan, Algorithm
/// 8.3.1) on the trailing (5-K)x(5-K) block, with compile-time sizes throughout.
template <int K>
void householderStep(Matrix6& a, Vector6& d, Eigen::Matrix<double, 5, 1>& e) noexcept {
  constexpr int kM = 5 - K;
  using VectorM = Eigen::Matrix<double, kM, 1>;
  VectorM v = a.template block<kM, 1>(K + 1, K);
  d(K) = a(K, K);
  const double sigma = v.norm();
  if (sigma == 0.0) {
    e(K) = 0.0;
    return;
  }
  const double alpha = v(0) > 0.0 ? -sigma : sigma;
  e(K) = alpha;
  v(0) -= alpha;
  const double beta = 2.0 / v.squaredNorm();
  auto block = a.template block<kM, kM>(K + 1, K + 1);
  const VectorM p = beta * (block * v);
  const VectorM w = p - (0.5 * beta * p.dot(v)) * v;
  block.noalias() -= v * w.transpose() + w * v.transpose();
}

}  // namespace

void tridiagonalize(Matrix6 a, Vector6& d, Eigen::Matrix<double, 5, 1>& e) noexcept {
  householderStep<0>(a, d, e);
  householderStep<1>(a, d, e);
  householderStep<2>(a, d, e);
  householderStep<3>(a, d, e);
  d(4) = a(4, 4);
  d(5) = a(5, 5);
  e(4) = a(5, 4);
}

void extremeEigenvalues(const Vector6& d, const Eigen::Matrix<double, 5, 1>& e, double& smallest,
                        double& largest) noexcept {
  constexpr int kN = 6;
  // Gershgorin bounds: every eigenvalue lies in [lo, hi]. From outside the spectrum Laguerre's
  // method converges monotonically (cubically near the root) to the extreme root on that side.
  // Both iterations run in one loop so their dependency chains overlap.
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (int i = 0; i < kN; ++i) {
    const double r = (i > 0 ? std::abs(e(i - 1)) : 0.0) + (i < kN - 1 ? std::abs(e(i)) : 0.0);
    lo = std::min(lo, d(i) - r);
    hi = std::max(hi, d(i) + r);
  }
  // Laguerre converges cubically: once a step is below 1e-6 of the current value, the relative
  // error left after it is of order 1e-18, so that step is the last.
  constexpr double kRelativeTolerance = 1e-6;
  // A = Js^T Js is positive semi-definite, so 0 is a closer lower start than a negative bound.
  lo = std::max(lo, 0.0);
  std::array<double, 2> x = {lo, hi};
  std::array<bool, 2> done = {false, false};
  for (int iteration = 0; iteration < 30 && !(done[0] && done[1]); ++iteration) {
    // p_k(x) = det of the leading k x k block of (T - x I), with first and second derivatives.
    std::array<double, 2> p2{0.0, 0.0}, p1{1.0, 1.0}, dp2{0.0, 0.0}, dp1{0.0, 0.0}, ddp2{0.0, 0.0},
        ddp1{0.0, 0.0};
    for (int k = 0; k < kN; ++k) {
      const double off = k > 0 ? e(k - 1) * e(k - 1) : 0.0;
      for (int s = 0; s < 2; ++s) {
        const double diag = d(k) - x[s];
        const double p = diag * p1[s] - off * p2[s];
        const double dp = -p1[s] + diag * dp1[s] - off * dp2[s];
        const double ddp = -2.0 * dp1[s] + diag * ddp1[s] - off * ddp2[s];
        p2[s] = p1[s];
        p1[s] = p;
        dp2[s] = dp1[s];
        dp1[s] = dp;
        ddp2[s] = ddp1[s];
        ddp1[s] = ddp;
      }
    }
    for (int s = 0; s < 2; ++s) {
      if (done[s]) continue;
      if (p1[s] == 0.0) {
        done[s] = true;
        continue;
      }
      const double g = dp1[s] / p1[s];
      const double h = g * g - ddp1[s] / p1[s];
      const double root = std::sqrt(std::max(0.0, (kN - 1) * (kN * h - g * g)));
      const double denominator = g >= 0.0 ? g + root : g - root;
      const double step = denominator != 0.0 ? kN / denominator : 0.0;
      x[s] -= step;
      done[s] = !(std::abs(step) > kRelativeTolerance * std::abs(x[s]));
    }
  }
  smallest = x[0];
  largest = x[1];
}

}  // namespace detail

FkResult solveForwardKinematics(const StringPlatform& platform, const Vector6& lengths_mm,
                                const Pose& guess, const FkOptions& options) noexcept {
  FkResult result;
  Pose& x = result.T_ring_helmet;
  x = guess;
  Vector6 l;
  Matrix6 j;
  Eigen::PartialPivLU<Matrix6> lu;
  bool converged = false;
  bool pivots_ok = false;  // LU pivot test of the latest step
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
    // Cheap near-singularity test on the LU pivots (smallest/largest |U_ii|); the reported
    // condition number is the exact 2-norm one, computed once at the solution.
    const Vector6 pivots = lu.matrixLU().diagonal().cwiseAbs();
    pivots_ok = pivots.minCoeff() * options.max_condition > pivots.maxCoeff();
    if (!pivots_ok) {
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
  bool near_singular = false;
  if (options.compute_condition) {
    result.condition = scaledCondition(j);
    near_singular = result.condition > options.max_condition;
  } else {
    // The pivot test of the last step (a pose within the final step of the solution).
    result.condition = std::numeric_limits<double>::quiet_NaN();
    if (result.iterations == 0) {
      const Eigen::PartialPivLU<Matrix6> final_lu(scaleRotationColumns(j));
      const Vector6 pivots = final_lu.matrixLU().diagonal().cwiseAbs();
      pivots_ok = pivots.minCoeff() * options.max_condition > pivots.maxCoeff();
    }
    near_singular = !pivots_ok;
  }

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
  result.status = near_singular ? FkStatus::kNearSingular : FkStatus::kConverged;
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
