// SPDX-License-Identifier: MIT
// Kinematics benchmarks: FK warm along a 1 kHz head trajectory and cold from nominal, side by side
// with Eigen's unsupported Levenberg-Marquardt on the same problem; IK + Jacobian per call.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <unsupported/Eigen/NonLinearOptimization>
#include <vector>

#include "petmoco/kin/forward_kinematics.hpp"

namespace {

using petmoco::kin::Counts;
using petmoco::kin::FkResult;
using petmoco::kin::FkStatus;
using petmoco::kin::ForwardKinematicsTracker;
using petmoco::kin::kNumStrings;
using petmoco::kin::Matrix6;
using petmoco::kin::Pose;
using petmoco::kin::StringPlatform;
using petmoco::kin::Vector6;

constexpr double kPi = 3.14159265358979323846;

const StringPlatform& platform() {
  static const StringPlatform p = StringPlatform::proposedGeometry();
  return p;
}

/// The head-like motion of docs/kinematics.md (20 mm p2p at 0.85 Hz, 15 mm at 1.7 Hz,
/// 3-5 deg), sampled at 1 kHz over 20 s (a whole number of periods, so it wraps smoothly).
Pose headPose(double t) {
  const double w1 = 2 * kPi * 0.85 * t;
  const double w2 = 2 * kPi * 1.7 * t;
  return Pose::fromXyzRpyDeg(10 * std::sin(w1), 7.5 * std::sin(w2), 5 * std::cos(w2),
                             4 * std::sin(w2), 5 * std::sin(w1), 3 * std::cos(w1));
}

/// Encoder-quantised lengths (1/60 mm) along the trajectory, as the encoder interface sees them.
const std::vector<Vector6>& trajectoryLengths() {
  static const std::vector<Vector6> lengths = [] {
    std::vector<Vector6> out;
    for (int n = 0; n < 20000; ++n) {
      const Vector6 c = platform().countsFromLengths(platform().lengths(headPose(n * 1e-3)));
      Counts counts{};
      for (int i = 0; i < kNumStrings; ++i)
        counts[i] = static_cast<std::int32_t>(std::lround(c(i)));
      out.push_back(platform().lengthsFromCounts(counts));
    }
    return out;
  }();
  return lengths;
}

/// Exact lengths at random poses over the +-20 mm / +-10 deg envelope.
const std::vector<Vector6>& envelopeLengths() {
  static const std::vector<Vector6> lengths = [] {
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> t(-20.0, 20.0), a(-10.0, 10.0);
    std::vector<Vector6> out;
    for (int n = 0; n < 4096; ++n) {
      const double x = t(rng), y = t(rng), z = t(rng), r = a(rng), p = a(rng), w = a(rng);
      out.push_back(platform().lengths(Pose::fromXyzRpyDeg(x, y, z, r, p, w)));
    }
    return out;
  }();
  return lengths;
}

void reportIterations(benchmark::State& state, double iterations, double failures) {
  state.counters["iter/solve"] = benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
  state.counters["failures"] = failures;
}

/// Argument 1: report the exact condition number (the default); 0: skip it.
petmoco::kin::FkOptions optionsFor(const benchmark::State& state) {
  petmoco::kin::FkOptions options;
  options.compute_condition = state.range(0) != 0;
  return options;
}

void BM_FkWarm1kHzTrajectory(benchmark::State& state) {
  const std::vector<Vector6>& l = trajectoryLengths();
  ForwardKinematicsTracker tracker(platform(), optionsFor(state), headPose(0.0));
  std::size_t k = 0;
  double iterations = 0, failures = 0;
  for (auto _ : state) {
    const FkResult r = tracker.update(l[k]);
    benchmark::DoNotOptimize(r);
    iterations += r.iterations;
    failures += r.status != FkStatus::kConverged;
    if (++k == l.size()) k = 0;
  }
  reportIterations(state, iterations, failures);
}
BENCHMARK(BM_FkWarm1kHzTrajectory)->ArgName("condition")->Arg(1)->Arg(0);

void BM_FkColdFromNominal(benchmark::State& state) {
  const std::vector<Vector6>& l = envelopeLengths();
  const petmoco::kin::FkOptions options = optionsFor(state);
  std::size_t k = 0;
  double iterations = 0, failures = 0;
  for (auto _ : state) {
    const FkResult r =
        petmoco::kin::solveForwardKinematics(platform(), l[k], Pose::identity(), options);
    benchmark::DoNotOptimize(r);
    iterations += r.iterations;
    failures += r.status != FkStatus::kConverged;
    if (++k == l.size()) k = 0;
  }
  reportIterations(state, iterations, failures);
}
BENCHMARK(BM_FkColdFromNominal)->ArgName("condition")->Arg(1)->Arg(0);

/// The same least-squares problem for Eigen's unsupported LevenbergMarquardt (MINPACK lmder):
/// unknowns x = [t; w] with R = exp([w]x) R0, residual l(x) - l_meas, analytic Jacobian
/// [u^T, ((R p) x u)^T J_l(w)] with J_l the left Jacobian of SO(3). Its API works on dynamic
/// vectors, so unlike solveForwardKinematics it allocates per solve.
struct LmFunctor {
  using Scalar = double;
  const StringPlatform* platform;
  Vector6 measured;
  Eigen::Matrix3d r0;

  int inputs() const { return 6; }
  int values() const { return 6; }

  Pose pose(const Eigen::VectorXd& x) const {
    Pose p;
    p.translation_mm = x.head<3>();
    p.rotation = petmoco::kin::expSo3(x.tail<3>()) * r0;
    return p;
  }
  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& fvec) const {
    fvec = platform->lengths(pose(x)) - measured;
    return 0;
  }
  int df(const Eigen::VectorXd& x, Eigen::MatrixXd& fjac) const {
    Vector6 l;
    Matrix6 j;
    platform->lengthsAndJacobian(pose(x), l, j);
    const Eigen::Vector3d w = x.tail<3>();
    const double th = w.norm();
    const Eigen::Matrix3d k = petmoco::kin::skew(w);
    Eigen::Matrix3d jl = Eigen::Matrix3d::Identity();
    if (th > 1e-8) {
      jl += (1 - std::cos(th)) / (th * th) * k + (th - std::sin(th)) / (th * th * th) * (k * k);
    } else {
      jl += 0.5 * k;
    }
    fjac.resize(6, 6);
    fjac.leftCols<3>() = j.leftCols<3>();
    fjac.rightCols<3>() = j.rightCols<3>() * jl;
    return 0;
  }
};

struct LmOutcome {
  Pose pose;
  int iterations;
  double residual_mm;
};

LmOutcome solveLm(const Vector6& measured, const Pose& guess) {
  LmFunctor f{&platform(), measured, guess.rotation};
  Eigen::LevenbergMarquardt<LmFunctor> lm(f);
  lm.parameters.ftol = 1e-20;
  lm.parameters.xtol = 1e-14;
  lm.parameters.gtol = 0.0;
  lm.parameters.maxfev = 100;
  Eigen::VectorXd x(6);
  x << guess.translation_mm, Eigen::Vector3d::Zero();
  lm.minimize(x);
  const Pose p = f.pose(x);
  return {p, static_cast<int>(lm.iter), (platform().lengths(p) - measured).cwiseAbs().maxCoeff()};
}

void BM_EigenLmWarm1kHzTrajectory(benchmark::State& state) {
  const std::vector<Vector6>& l = trajectoryLengths();
  Pose last = headPose(0.0);
  std::size_t k = 0;
  double iterations = 0, failures = 0;
  for (auto _ : state) {
    const LmOutcome r = solveLm(l[k], last);
    benchmark::DoNotOptimize(r);
    last = r.pose;
    iterations += r.iterations;
    failures += !(r.residual_mm < 1e-9);
    if (++k == l.size()) k = 0;
  }
  reportIterations(state, iterations, failures);
}
BENCHMARK(BM_EigenLmWarm1kHzTrajectory);

void BM_EigenLmColdFromNominal(benchmark::State& state) {
  const std::vector<Vector6>& l = envelopeLengths();
  std::size_t k = 0;
  double iterations = 0, failures = 0;
  for (auto _ : state) {
    const LmOutcome r = solveLm(l[k], Pose::identity());
    benchmark::DoNotOptimize(r);
    iterations += r.iterations;
    failures += !(r.residual_mm < 1e-9);
    if (++k == l.size()) k = 0;
  }
  reportIterations(state, iterations, failures);
}
BENCHMARK(BM_EigenLmColdFromNominal);

void BM_IkAndJacobian(benchmark::State& state) {
  std::vector<Pose> poses;
  for (int n = 0; n < 1000; ++n) poses.push_back(headPose(n * 1e-3));
  std::size_t k = 0;
  Vector6 l;
  Matrix6 j;
  for (auto _ : state) {
    platform().lengthsAndJacobian(poses[k], l, j);
    benchmark::DoNotOptimize(l);
    benchmark::DoNotOptimize(j);
    if (++k == poses.size()) k = 0;
  }
}
BENCHMARK(BM_IkAndJacobian);

void BM_TwistFromStringRates(benchmark::State& state) {
  const Pose pose = headPose(0.3);
  Vector6 rates;
  rates << 10, -20, 30, -40, 50, -60;
  for (auto _ : state) {
    benchmark::DoNotOptimize(rates);
    const Vector6 twist = platform().twistFromStringRates(pose, rates);
    benchmark::DoNotOptimize(twist);
  }
}
BENCHMARK(BM_TwistFromStringRates);

void BM_ScaledCondition(benchmark::State& state) {
  const Matrix6 j = platform().jacobian(headPose(0.3));
  for (auto _ : state) {
    benchmark::DoNotOptimize(j);
    const double c = petmoco::kin::scaledCondition(j);
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_ScaledCondition);

}  // namespace

BENCHMARK_MAIN();
