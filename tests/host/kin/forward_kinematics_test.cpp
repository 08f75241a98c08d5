// SPDX-License-Identifier: MIT
// Tests of forward kinematics: round trip, cold-start coverage, warm tracking, quantisation
// noise against linear error propagation, and the failure statuses.
#include "petmoco/kin/forward_kinematics.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <random>

#include "test_util.hpp"

namespace petmoco::kin {
namespace {

using test::kPi;
using test::randomEnvelopePose;
using test::rotationError;
using test::translationError;

TEST(ForwardKinematics, RoundTripsRandomEnvelopePosesBelowOneNanometre) {
  const StringPlatform platform = StringPlatform::proposedGeometry();
  std::mt19937_64 rng(1);
  for (int k = 0; k < 5000; ++k) {
    const Pose truth = randomEnvelopePose(rng);
    const FkResult r = solveForwardKinematics(platform, platform.lengths(truth), Pose::identity());
    ASSERT_EQ(r.status, FkStatus::kConverged) << k;
    ASSERT_LT(translationError(r.T_ring_helmet, truth), 1e-9) << k;
    // Rotation error expressed at the characteristic length (100 mm).
    ASSERT_LT(rotationError(r.T_ring_helmet, truth) * kCharacteristicLengthMm, 1e-9) << k;
    ASSERT_LT(r.residual_mm, 1e-9);
    ASSERT_GT(r.condition, 1.0);
  }
}

TEST(ForwardKinematics, ColdStartFromNominalConvergesEverywhereInTheEnvelope) {
  // Every corner, edge and face centre of the +-20 mm / +-10 deg box (3^6 = 729 poses) plus
  // random interior poses, each solved from the nominal pose.
  const StringPlatform platform = StringPlatform::proposedGeometry();
  int worst_iterations = 0;
  long total_iterations = 0;
  int solves = 0;
  auto check = [&](const Pose& truth) {
    const FkResult r = solveForwardKinematics(platform, platform.lengths(truth), Pose::identity());
    EXPECT_EQ(r.status, FkStatus::kConverged) << truth.toXyzRpyDeg().transpose();
    EXPECT_LT(translationError(r.T_ring_helmet, truth), 1e-9);
    EXPECT_LT(rotationError(r.T_ring_helmet, truth), 1e-11);
    EXPECT_FALSE(r.damped);
    worst_iterations = std::max(worst_iterations, r.iterations);
    total_iterations += r.iterations;
    ++solves;
  };
  const double steps[3] = {-1.0, 0.0, 1.0};
  for (double x : steps)
    for (double y : steps)
      for (double z : steps)
        for (double a : steps)
          for (double b : steps)
            for (double c : steps)
              check(Pose::fromXyzRpyDeg(20 * x, 20 * y, 20 * z, 10 * a, 10 * b, 10 * c));
  std::mt19937_64 rng(2);
  for (int k = 0; k < 20000; ++k) check(randomEnvelopePose(rng));
  // Reference 2.3 measured a mean of 4.09 and a maximum of 6 iterations (to 1e-6 mm there).
  EXPECT_LE(worst_iterations, 7);
  EXPECT_LT(static_cast<double>(total_iterations) / solves, 5.5);
}

TEST(ForwardKinematics, WarmStartTracksA1kHzHeadTrajectoryInFewIterations) {
  // The head-like motion of reference 2.3 (20 mm at 0.85 Hz, 15 mm at 1.7 Hz, 3-5 deg) at 1 kHz.
  const StringPlatform platform = StringPlatform::proposedGeometry();
  ForwardKinematicsTracker tracker(platform);
  int worst = 0;
  long total = 0;
  for (int n = 0; n < 5000; ++n) {
    const double t = n * 1e-3;
    const double w1 = 2 * kPi * 0.85 * t, w2 = 2 * kPi * 1.7 * t;
    const Pose truth = Pose::fromXyzRpyDeg(10 * std::sin(w1), 7.5 * std::sin(w2), 5 * std::cos(w2),
                                           4 * std::sin(w2), 5 * std::sin(w1), 3 * std::cos(w1));
    const FkResult r = tracker.update(platform.lengths(truth));
    ASSERT_EQ(r.status, FkStatus::kConverged) << n;
    ASSERT_LT(translationError(r.T_ring_helmet, truth), 1e-9) << n;
    worst = std::max(worst, r.iterations);
    total += r.iterations;
  }
  // About 0.1 mm per step; Newton's error squares each iteration (0.1 -> 1e-4 -> 1e-10 mm).
  EXPECT_LE(worst, 4);
  EXPECT_LE(static_cast<double>(total) / 5000.0, 3.5);
}

TEST(ForwardKinematics, QuantisedLengthsGiveThePoseNoiseOfLinearErrorPropagation) {
  // Lengths quantised to 1/60 mm have errors uniform in +-1/120 mm, sigma_L = (1/60)/sqrt(12).
  // Linear propagation: pose error = J^-1 * length error, covariance sigma_L^2 (J^T J)^-1.
  const StringPlatform platform = StringPlatform::proposedGeometry();
  const double sigma_l = (1.0 / 60.0) / std::sqrt(12.0);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> jitter(-0.5, 0.5);  // mm / deg around nominal
  const int n = 4000;
  Vector6 sum_sq_measured = Vector6::Zero();
  Vector6 sum_sq_predicted = Vector6::Zero();
  double worst_linearisation = 0.0;
  for (int k = 0; k < n; ++k) {
    const Pose truth = Pose::fromXyzRpyDeg(jitter(rng), jitter(rng), jitter(rng), jitter(rng),
                                           jitter(rng), jitter(rng));
    const Vector6 l = platform.lengths(truth);
    Counts counts{};
    const Vector6 c = platform.countsFromLengths(l);
    for (int i = 0; i < kNumStrings; ++i) counts[i] = static_cast<std::int32_t>(std::lround(c(i)));
    const Vector6 lq = platform.lengthsFromCounts(counts);
    const FkResult r = solveForwardKinematics(platform, lq, truth);
    ASSERT_EQ(r.status, FkStatus::kConverged);
    Vector6 e;
    e.head<3>() = r.T_ring_helmet.translation_mm - truth.translation_mm;
    e.tail<3>() = logSo3(r.T_ring_helmet.rotation * truth.rotation.transpose());
    const Matrix6 j = platform.jacobian(truth);
    const Vector6 linear = j.partialPivLu().solve(lq - l);
    worst_linearisation = std::max(worst_linearisation, (e - linear).cwiseAbs().maxCoeff());
    sum_sq_measured += e.cwiseAbs2();
    const Matrix6 jinv = j.inverse();
    sum_sq_predicted += (sigma_l * sigma_l) * (jinv * jinv.transpose()).diagonal();
  }
  // Each sample's error is the linear prediction up to second order (|dl| < 0.01 mm, errors
  // ~0.005 mm): the difference is 1000 times smaller than the error itself.
  EXPECT_LT(worst_linearisation, 1e-5);
  const Vector6 measured = (sum_sq_measured / n).cwiseSqrt();
  const Vector6 predicted = (sum_sq_predicted / n).cwiseSqrt();
  for (int k = 0; k < 6; ++k) {
    // Standard deviation from 4000 samples: relative standard error about 1/sqrt(2n) = 1.1 %.
    EXPECT_NEAR(measured(k) / predicted(k), 1.0, 0.05) << k;
  }
  // Reference 1.2: sigma_pos ~ 0.005/0.005/0.003 mm and sigma_rot ~ 0.003 deg at nominal.
  EXPECT_NEAR(predicted(0), 0.005, 0.001);
  EXPECT_NEAR(predicted(1), 0.005, 0.001);
  EXPECT_NEAR(predicted(2), 0.003, 0.001);
  for (int k = 3; k < 6; ++k) EXPECT_NEAR(predicted(k) * 180 / kPi, 0.003, 0.0015) << k;
}

TEST(ForwardKinematics, MirrorAssemblyModeIsFlaggedImplausible) {
  // Reflecting the helmet through the encoder plane z = 85 mm keeps every length (all b_i lie in
  // that plane and all p_i in the helmet's z = 0 plane): t' = (0, 0, 170), R' = I at nominal.
  const StringPlatform platform = StringPlatform::proposedGeometry();
  const Vector6 l = platform.lengths(Pose::identity());
  const Pose mirror_guess = Pose::fromXyzRpyDeg(1, -1, 168, 2, -1, 1);
  const FkResult r = solveForwardKinematics(platform, l, mirror_guess);
  EXPECT_EQ(r.status, FkStatus::kImplausible);
  EXPECT_NEAR(r.T_ring_helmet.translation_mm.z(), 170.0, 1e-6);
  EXPECT_LT(r.residual_mm, 1e-9);
  FkOptions no_check;
  no_check.check_plausibility = false;
  EXPECT_EQ(solveForwardKinematics(platform, l, mirror_guess, no_check).status,
            FkStatus::kConverged);
}

TEST(ForwardKinematics, HelmetOriginAboveTheEncoderPlaneIsImplausibleEvenWithDescendingStrings) {
  // The second plausibility rule alone: helmet points 100 mm below the helmet
  // origin, the origin 5 mm above the encoder plane (z = 85 mm), every string
  // still descending from its exit.
  const StringPlatform base = StringPlatform::proposedGeometry();
  std::array<StringSpec, kNumStrings> specs{};
  for (int i = 0; i < kNumStrings; ++i) {
    specs[i] = base.spec(i);
    specs[i].p_helmet_mm.z() -= 100.0;
  }
  const StringPlatform platform(specs, "points below the origin");
  const Pose above = Pose::fromXyzRpyDeg(0, 0, 90, 0, 0, 0);
  ASSERT_LT(platform.jacobian(above).col(2).maxCoeff(), 0.0) << "every string descends";
  const Vector6 l = platform.lengths(above);
  const Pose guess = Pose::fromXyzRpyDeg(0.5, -0.5, 89, 0.2, 0.1, -0.1);
  const FkResult r = solveForwardKinematics(platform, l, guess);
  EXPECT_LT(r.residual_mm, 1e-9);
  EXPECT_EQ(r.status, FkStatus::kImplausible);
  // 10 mm below the plane it is plausible.
  const Pose below = Pose::fromXyzRpyDeg(0, 0, 75, 0, 0, 0);
  EXPECT_EQ(solveForwardKinematics(platform, platform.lengths(below), guess).status,
            FkStatus::kConverged);
}

TEST(ForwardKinematics, ConditionEqualToItsLimitIsNotNearSingular) {
  // Solved once, then started at the solution (no iteration: the same Jacobian,
  // the same condition number c): max_condition = c passes, the next double
  // below c flags it.
  const StringPlatform platform = StringPlatform::proposedGeometry();
  const Pose truth = Pose::fromXyzRpyDeg(4, -3, 2, 3, -2, 5);
  const Vector6 l = platform.lengths(truth);
  const FkResult first = solveForwardKinematics(platform, l, Pose::identity());
  ASSERT_EQ(first.status, FkStatus::kConverged);
  FkOptions at;
  at.max_condition = first.condition;
  const FkResult again = solveForwardKinematics(platform, l, first.T_ring_helmet, at);
  ASSERT_EQ(again.iterations, 0);
  ASSERT_EQ(again.condition, first.condition);
  EXPECT_EQ(again.status, FkStatus::kConverged);
  FkOptions below = at;
  below.max_condition = std::nextafter(first.condition, 0.0);
  EXPECT_EQ(solveForwardKinematics(platform, l, first.T_ring_helmet, below).status,
            FkStatus::kNearSingular);
}

TEST(ForwardKinematics, JumpBeyondTheStepBoundIsFlaggedImplausible) {
  const StringPlatform platform = StringPlatform::proposedGeometry();
  FkOptions options;
  options.max_step_mm = 1.0;
  options.max_step_deg = 0.5;
  const Pose start = Pose::fromXyzRpyDeg(2, 0, 0, 0, 0, 0);
  // 0.9 mm and 0.4 deg away: accepted. 3 mm away, or 1 deg: rejected.
  EXPECT_EQ(
      solveForwardKinematics(platform, platform.lengths(Pose::fromXyzRpyDeg(2.9, 0, 0, 0, 0, 0.4)),
                             start, options)
          .status,
      FkStatus::kConverged);
  EXPECT_EQ(solveForwardKinematics(
                platform, platform.lengths(Pose::fromXyzRpyDeg(5, 0, 0, 0, 0, 0)), start, options)
                .status,
            FkStatus::kImplausible);
  EXPECT_EQ(solveForwardKinematics(
                platform, platform.lengths(Pose::fromXyzRpyDeg(2, 0, 0, 1, 0, 0)), start, options)
                .status,
            FkStatus::kImplausible);
}

TEST(ForwardKinematics, NearSingularGeometryUsesDampedLeastSquaresAndSaysSo) {
  // Shrink the helmet points to a 1 mm ellipse: rotations barely change the lengths, so the
  // scaled Jacobian is close to rank 3 (its condition number is in the hundreds).
  const StringPlatform base = StringPlatform::proposedGeometry();
  std::array<StringSpec, kNumStrings> specs{};
  for (int i = 0; i < kNumStrings; ++i) {
    specs[i] = base.spec(i);
    specs[i].p_helmet_mm *= 0.01;
  }
  // Load-time validation rejects such a geometry (coincident points, ill-conditioned envelope);
  // this test switches those checks off to exercise the solver's own near-singular path.
  GeometryLimits relaxed;
  relaxed.min_point_separation_mm = 0.0;
  relaxed.max_condition = std::numeric_limits<double>::infinity();
  const StringPlatform platform(specs, "tiny helmet", relaxed);
  EXPECT_GT(scaledCondition(platform.jacobian(Pose::identity())), 100.0);
  const Pose truth = Pose::fromXyzRpyDeg(3, -2, 1, 0.5, 0.3, -0.2);
  FkOptions options;
  options.max_iterations = 50;
  const FkResult r =
      solveForwardKinematics(platform, platform.lengths(truth), Pose::identity(), options);
  EXPECT_EQ(r.status, FkStatus::kNearSingular);
  EXPECT_TRUE(r.damped);
  EXPECT_LT(r.residual_mm, 1e-9);
  EXPECT_GT(r.condition, options.max_condition);
  // The lengths still fix the translation well.
  EXPECT_LT(translationError(r.T_ring_helmet, truth), 1e-3);

  // Without the condition number the LU pivot ratio still flags it.
  options.compute_condition = false;
  const FkResult fast =
      solveForwardKinematics(platform, platform.lengths(truth), Pose::identity(), options);
  EXPECT_EQ(fast.status, FkStatus::kNearSingular);
  EXPECT_TRUE(std::isnan(fast.condition));
}

TEST(ForwardKinematics, SkippingTheConditionNumberGivesTheSamePose) {
  const StringPlatform platform = StringPlatform::proposedGeometry();
  FkOptions fast;
  fast.compute_condition = false;
  std::mt19937_64 rng(17);
  for (int k = 0; k < 500; ++k) {
    const Pose truth = randomEnvelopePose(rng);
    const Vector6 l = platform.lengths(truth);
    const FkResult a = solveForwardKinematics(platform, l, Pose::identity());
    const FkResult b = solveForwardKinematics(platform, l, Pose::identity(), fast);
    ASSERT_EQ(b.status, FkStatus::kConverged);
    ASSERT_TRUE(std::isnan(b.condition));
    ASSERT_EQ(a.iterations, b.iterations);
    ASSERT_EQ(a.T_ring_helmet.translation_mm, b.T_ring_helmet.translation_mm);
  }
  // Already at the solution: no step is taken, and the pivot test still runs.
  const FkResult at =
      solveForwardKinematics(platform, platform.lengths(Pose::identity()), Pose::identity(), fast);
  EXPECT_EQ(at.status, FkStatus::kConverged);
  EXPECT_EQ(at.iterations, 0);
}

TEST(ForwardKinematics, IterationCapAndNonFiniteInputReportNotConverged) {
  const StringPlatform platform = StringPlatform::proposedGeometry();
  const Vector6 l = platform.lengths(Pose::fromXyzRpyDeg(15, -15, 10, 8, -8, 8));
  FkOptions one;
  one.max_iterations = 1;
  const FkResult r = solveForwardKinematics(platform, l, Pose::identity(), one);
  EXPECT_EQ(r.status, FkStatus::kNotConverged);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_GT(r.residual_mm, 1e-6);
  Vector6 bad = l;
  bad(3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solveForwardKinematics(platform, bad, Pose::identity()).status,
            FkStatus::kNotConverged);
}

TEST(ForwardKinematicsTracker, KeepsTheLastGoodPoseWhenASampleIsRejected) {
  const StringPlatform platform = StringPlatform::proposedGeometry();
  FkOptions options;
  options.max_step_mm = 1.0;
  ForwardKinematicsTracker tracker(platform, options);
  const Pose a = Pose::fromXyzRpyDeg(0.5, 0, 0, 0, 0, 0);
  EXPECT_EQ(tracker.update(platform.lengths(a)).status, FkStatus::kConverged);
  EXPECT_LT(translationError(tracker.lastAccepted(), a), 1e-9);
  const FkResult jump = tracker.update(platform.lengths(Pose::fromXyzRpyDeg(10, 0, 0, 0, 0, 0)));
  EXPECT_EQ(jump.status, FkStatus::kImplausible);
  EXPECT_LT(translationError(tracker.lastAccepted(), a), 1e-9);
}

TEST(ScaledCondition, EqualsTheRatioOfExtremeSingularValues) {
  // Independent value: Eigen's JacobiSVD of the column-scaled Jacobian.
  auto svd_condition = [](const Matrix6& j) {
    Matrix6 js = j;
    js.rightCols<3>() /= kCharacteristicLengthMm;
    const Eigen::JacobiSVD<Matrix6> svd(js);
    return svd.singularValues()(0) / svd.singularValues()(5);
  };
  const StringPlatform platform = StringPlatform::proposedGeometry();
  std::mt19937_64 rng(13);
  for (int k = 0; k < 2000; ++k) {
    const Matrix6 j = platform.jacobian(randomEnvelopePose(rng));
    const double expected = svd_condition(j);
    ASSERT_NEAR(scaledCondition(j), expected, 1e-9 * expected) << k;
  }
  // General matrices, from well to badly conditioned. Going through J^T J squares the condition
  // number, so the relative accuracy is about eps * cond^2 (ample for a monitor at cond 30).
  for (int k = 0; k < 500; ++k) {
    Matrix6 q1 = Eigen::HouseholderQR<Matrix6>(Matrix6::Random()).householderQ();
    Matrix6 q2 = Eigen::HouseholderQR<Matrix6>(Matrix6::Random()).householderQ();
    Vector6 sv = Vector6::Random().cwiseAbs() + Vector6::Constant(0.1);
    sv(k % 6) = std::pow(10.0, -(k % 5));
    const Matrix6 j = q1 * sv.asDiagonal() * q2;
    const double expected = svd_condition(j);
    const double tolerance = 1e-10 + 1e-15 * expected * expected;
    ASSERT_NEAR(scaledCondition(j), expected, tolerance * expected) << k << " cond " << expected;
  }
  Matrix6 singular = platform.jacobian(Pose::identity());
  singular.row(4) = singular.row(1);
  // Through J^T J an exactly singular J reads about 1/sqrt(eps) = 7e7 (or infinity).
  EXPECT_GT(scaledCondition(singular), 1e7);
}

TEST(FkStatus, HasReadableNames) {
  EXPECT_STREQ(toString(FkStatus::kConverged), "converged");
  EXPECT_STREQ(toString(FkStatus::kNotConverged), "not converged");
  EXPECT_STREQ(toString(FkStatus::kNearSingular), "near singular");
  EXPECT_STREQ(toString(FkStatus::kImplausible), "implausible");
}

}  // namespace
}  // namespace petmoco::kin
