// SPDX-License-Identifier: MIT
// Tests of kinematic calibration on simulated robot-measured poses.
#include "petmoco/kin/calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "petmoco/error.hpp"
#include "test_util.hpp"

namespace petmoco::kin {
namespace {

/// The proposed geometry with every coordinate of every point and every offset perturbed by
/// N(0, sigma) (the "as built" geometry the calibration must find).
StringPlatform perturbedGeometry(std::mt19937_64& rng, double sigma_mm) {
  const StringPlatform nominal = StringPlatform::proposedGeometry();
  std::normal_distribution<double> n(0.0, sigma_mm);
  std::array<StringSpec, kNumStrings> specs{};
  for (int i = 0; i < kNumStrings; ++i) {
    specs[i] = nominal.spec(i);
    for (int k = 0; k < 3; ++k) {
      specs[i].b_ring_mm(k) += n(rng);
      specs[i].p_helmet_mm(k) += n(rng);
    }
    specs[i].offset_mm += n(rng);
  }
  return StringPlatform(specs, "as built");
}

/// Poses over the envelope with the counts the true geometry's encoders would read (rounded).
std::vector<CalibrationSample> simulate(const StringPlatform& truth, int n, std::mt19937_64& rng) {
  std::vector<CalibrationSample> samples;
  for (int k = 0; k < n; ++k) {
    CalibrationSample s;
    s.T_ring_helmet = test::randomEnvelopePose(rng);
    const Vector6 c = truth.countsFromLengths(truth.lengths(s.T_ring_helmet));
    for (int i = 0; i < kNumStrings; ++i)
      s.counts[i] = static_cast<std::int32_t>(std::lround(c(i)));
    samples.push_back(s);
  }
  return samples;
}

TEST(Calibration, RecoversPerturbedGeometryFromSimulatedRobotPoses) {
  std::mt19937_64 rng(21);
  const StringPlatform nominal = StringPlatform::proposedGeometry();
  const StringPlatform truth = perturbedGeometry(rng, 0.5);
  const std::vector<CalibrationSample> samples = simulate(truth, 300, rng);
  const CalibrationResult result = calibrate(nominal, samples);
  ASSERT_TRUE(result.converged);

  // Residuals are the encoder quantisation, (1/60)/sqrt(12) = 0.0048 mm.
  const double sigma_q = (1.0 / 60.0) / std::sqrt(12.0);
  EXPECT_NEAR(result.rms_residual_mm, sigma_q, 0.15 * sigma_q);
  EXPECT_NEAR(result.noise_sigma_mm, sigma_q, 0.15 * sigma_q);
  // Rounding is at most half a count; the fitted model adds a little on top.
  EXPECT_LE(result.max_residual_mm, 0.5 / 60.0 + 3e-3);

  // Every parameter within 4.5 reported standard deviations of the truth, and the errors are
  // consistent with the reported covariance overall (chi-square per parameter near 1).
  double chi2 = 0.0;
  int count = 0;
  for (int i = 0; i < kNumStrings; ++i) {
    const StringSpec est = result.platform.spec(i);
    const StringSpec tru = truth.spec(i);
    const StringCalibration& q = result.strings[i];
    for (int k = 0; k < 3; ++k) {
      const double zb = (est.b_ring_mm(k) - tru.b_ring_mm(k)) / q.b_sigma_mm(k);
      const double zp = (est.p_helmet_mm(k) - tru.p_helmet_mm(k)) / q.p_sigma_mm(k);
      EXPECT_LT(std::abs(zb), 4.5) << "b" << i << k;
      EXPECT_LT(std::abs(zp), 4.5) << "p" << i << k;
      chi2 += zb * zb + zp * zp;
      count += 2;
    }
    const double zo = (est.offset_mm - tru.offset_mm) / q.offset_sigma_mm;
    EXPECT_LT(std::abs(zo), 4.5) << "offset" << i;
    chi2 += zo * zo;
    ++count;
    // The reported uncertainties are far below the 0.5 mm perturbation.
    EXPECT_LT(q.b_sigma_mm.maxCoeff(), 0.1);
    EXPECT_LT(q.p_sigma_mm.maxCoeff(), 0.1);
    EXPECT_LT(q.offset_sigma_mm, 0.1);
  }
  EXPECT_GT(chi2 / count, 0.4);
  EXPECT_LT(chi2 / count, 2.0);

  // What matters: lengths predicted at new poses. Nominal geometry is off by ~1 mm; the
  // calibrated one by no more than the quantisation plus the parameter uncertainty.
  const std::vector<CalibrationSample> validation = simulate(truth, 200, rng);
  double worst_nominal = 0.0, worst_calibrated = 0.0;
  for (const CalibrationSample& s : validation) {
    const Vector6 measured = truth.lengths(s.T_ring_helmet);
    worst_nominal = std::max(worst_nominal, (nominal.lengths(s.T_ring_helmet) - nominal.offsets() +
                                             truth.offsets() - measured)
                                                .cwiseAbs()
                                                .maxCoeff());
    const Vector6 predicted_len =
        result.platform.lengths(s.T_ring_helmet) - result.platform.offsets() + truth.offsets();
    worst_calibrated = std::max(worst_calibrated, (predicted_len - measured).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(worst_nominal, 0.3);
  EXPECT_LT(worst_calibrated, 0.02);
}

TEST(Calibration, ExactCountsGiveAnExactFitWhenCountsPerMmIsFine) {
  // With 5e4 counts/mm (near the finest the 24-bit counter allows over the envelope) the rounding
  // is 2e-5 mm and the fit must reproduce the truth closely.
  std::mt19937_64 rng(8);
  const StringPlatform nominal = StringPlatform::proposedGeometry();
  std::array<StringSpec, kNumStrings> specs{};
  const StringPlatform perturbed = perturbedGeometry(rng, 0.5);
  std::array<StringSpec, kNumStrings> nominal_specs{};
  for (int i = 0; i < kNumStrings; ++i) {
    specs[i] = perturbed.spec(i);
    specs[i].counts_per_mm = 5e4;
    nominal_specs[i] = nominal.spec(i);
    nominal_specs[i].counts_per_mm = 5e4;
  }
  const StringPlatform truth(specs, "truth");
  const std::vector<CalibrationSample> samples = simulate(truth, 100, rng);
  const CalibrationResult result = calibrate(StringPlatform(nominal_specs, "start"), samples);
  ASSERT_TRUE(result.converged);
  EXPECT_LT(result.rms_residual_mm, 2e-5 / std::sqrt(12.0));  // the rounding's RMS
  EXPECT_LT((result.platform.ringPoints() - truth.ringPoints()).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_LT((result.platform.helmetPoints() - truth.helmetPoints()).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_LT((result.platform.offsets() - truth.offsets()).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(Calibration, TooFewPosesIsAConfigError) {
  std::mt19937_64 rng(1);
  const StringPlatform nominal = StringPlatform::proposedGeometry();
  EXPECT_THROW(calibrate(nominal, simulate(nominal, 7, rng)), ConfigError);
}

}  // namespace
}  // namespace petmoco::kin
