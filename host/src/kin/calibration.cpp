// SPDX-License-Identifier: MIT
// Kinematic calibration by per-string Levenberg-Marquardt with covariance from the normal matrix.
#include "petmoco/kin/calibration.hpp"

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <cmath>
#include <string>

#include "petmoco/error.hpp"

namespace petmoco::kin {
namespace {

using Vector7 = Eigen::Matrix<double, 7, 1>;
using Matrix7 = Eigen::Matrix<double, 7, 7>;

/// Quantisation noise of a 60 count/mm encoder, (1/60)/sqrt(12) mm; weights the optional prior.
constexpr double kPriorReferenceSigmaMm = 0.0048;

struct StringProblem {
  const std::vector<CalibrationSample>* samples;
  int index;
  double counts_per_mm;
  Vector7 prior_mean;
  double prior_weight;  // (reference sigma / prior sigma)^2, 0 when off

  /// Sum of squared residuals (data plus prior) and, if asked, the normal equations.
  double evaluate(const Vector7& theta, Matrix7* normal, Vector7* gradient,
                  Eigen::Matrix<double, Eigen::Dynamic, 7>* jacobian) const {
    const Eigen::Vector3d b = theta.segment<3>(0);
    const Eigen::Vector3d p = theta.segment<3>(3);
    const double offset = theta(6);
    if (normal != nullptr) normal->setZero();
    if (gradient != nullptr) gradient->setZero();
    double cost = 0.0;
    for (std::size_t j = 0; j < samples->size(); ++j) {
      const CalibrationSample& s = (*samples)[j];
      const Eigen::Vector3d d = s.T_ring_helmet.translation_mm + s.T_ring_helmet.rotation * p - b;
      const double l = d.norm();
      const double r = l - offset - static_cast<double>(s.counts[index]) / counts_per_mm;
      cost += r * r;
      if (normal != nullptr || jacobian != nullptr) {
        const Eigen::Vector3d u = d / l;
        Eigen::Matrix<double, 1, 7> row;
        row.segment<3>(0) = -u.transpose();
        row.segment<3>(3) = u.transpose() * s.T_ring_helmet.rotation;
        row(6) = -1.0;
        if (normal != nullptr) {
          *normal += row.transpose() * row;
          *gradient += row.transpose() * r;
        }
        if (jacobian != nullptr) jacobian->row(static_cast<Eigen::Index>(j)) = row;
      }
    }
    if (prior_weight > 0.0) {
      const Vector7 dev = theta - prior_mean;
      cost += prior_weight * dev.squaredNorm();
      if (normal != nullptr) {
        normal->diagonal().array() += prior_weight;
        *gradient += prior_weight * dev;
      }
    }
    return cost;
  }
};

}  // namespace

CalibrationResult calibrate(const StringPlatform& initial,
                            const std::vector<CalibrationSample>& samples,
                            const CalibrationOptions& options) {
  constexpr int kParams = 7;
  if (samples.size() < 8) {
    throw ConfigError("calibrate: need at least 8 poses (7 parameters per string), got " +
                      std::to_string(samples.size()));
  }
  const double prior_weight = std::isfinite(options.prior_sigma_mm)
                                  ? (kPriorReferenceSigmaMm / options.prior_sigma_mm) *
                                        (kPriorReferenceSigmaMm / options.prior_sigma_mm)
                                  : 0.0;

  std::array<StringSpec, kNumStrings> specs{};
  std::array<StringCalibration, kNumStrings> quality{};
  std::array<Matrix7, kNumStrings> normals{};
  double total_sq = 0.0;
  double max_abs = 0.0;
  bool all_converged = true;

  for (int i = 0; i < kNumStrings; ++i) {
    const StringSpec start = initial.spec(i);
    Vector7 theta;
    theta << start.b_ring_mm, start.p_helmet_mm, start.offset_mm;
    StringProblem problem{&samples, i, start.counts_per_mm, theta, prior_weight};

    Matrix7 normal;
    Vector7 gradient;
    double cost = problem.evaluate(theta, &normal, &gradient, nullptr);
    double mu = 1e-6;
    StringCalibration& q = quality[i];
    for (q.iterations = 0; q.iterations < options.max_iterations; ++q.iterations) {
      Matrix7 damped = normal;
      damped.diagonal() += mu * normal.diagonal();
      const Vector7 step = -damped.ldlt().solve(gradient);
      if (!step.allFinite()) break;
      const Vector7 trial = theta + step;
      const double trial_cost = problem.evaluate(trial, nullptr, nullptr, nullptr);
      if (trial_cost <= cost) {
        theta = trial;
        cost = problem.evaluate(theta, &normal, &gradient, nullptr);
        mu = std::max(mu / 10.0, 1e-12);
        if (step.norm() < options.step_tolerance_mm) {
          q.converged = true;
          break;
        }
      } else {
        mu *= 10.0;
        if (mu > 1e12) break;
      }
    }
    // At the optimum rounding can make every trial step "worse" before the step tolerance is
    // met; accept when the undamped Gauss-Newton step is within 1000x the tolerance (1e-7 mm
    // by default), i.e. far below any parameter uncertainty.
    if (!q.converged) {
      const Vector7 step = -normal.ldlt().solve(gradient);
      q.converged = step.allFinite() && step.norm() < 1e3 * options.step_tolerance_mm;
    }
    all_converged = all_converged && q.converged;

    Eigen::Matrix<double, Eigen::Dynamic, kParams> jac(samples.size(), kParams);
    problem.evaluate(theta, &normal, &gradient, &jac);
    const Eigen::JacobiSVD<Eigen::Matrix<double, Eigen::Dynamic, kParams>> svd(jac);
    const auto& sv = svd.singularValues();
    q.condition =
        sv(kParams - 1) > 0.0 ? sv(0) / sv(kParams - 1) : std::numeric_limits<double>::infinity();
    double string_sq = 0.0;
    for (const CalibrationSample& s : samples) {
      const double l = (s.T_ring_helmet.translation_mm +
                        s.T_ring_helmet.rotation * theta.segment<3>(3) - theta.segment<3>(0))
                           .norm();
      const double r = l - theta(6) - static_cast<double>(s.counts[i]) / start.counts_per_mm;
      string_sq += r * r;
      max_abs = std::max(max_abs, std::abs(r));
    }
    q.rms_residual_mm = std::sqrt(string_sq / static_cast<double>(samples.size()));
    total_sq += string_sq;
    normals[i] = normal;

    StringSpec& out = specs[i];
    out.b_ring_mm = theta.segment<3>(0);
    out.p_helmet_mm = theta.segment<3>(3);
    out.offset_mm = theta(6);
    out.counts_per_mm = start.counts_per_mm;
  }

  const double n_obs = static_cast<double>(samples.size()) * kNumStrings;
  const double dof = n_obs - kNumStrings * kParams;
  const double sigma_sq = dof > 0.0 ? total_sq / dof : 0.0;
  for (int i = 0; i < kNumStrings; ++i) {
    StringCalibration& q = quality[i];
    // normal = J^T J (+ prior weight I); scale by the pooled noise variance.
    q.covariance = sigma_sq * normals[i].inverse();
    const Vector7 sd = q.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
    q.b_sigma_mm = sd.segment<3>(0);
    q.p_sigma_mm = sd.segment<3>(3);
    q.offset_sigma_mm = sd(6);
  }

  CalibrationResult result{StringPlatform(specs, initial.name() + "_calibrated")};
  result.rms_residual_mm = std::sqrt(total_sq / n_obs);
  result.max_residual_mm = max_abs;
  result.noise_sigma_mm = std::sqrt(sigma_sq);
  result.converged = all_converged;
  result.strings = quality;
  return result;
}

}  // namespace petmoco::kin
