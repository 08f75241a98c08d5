// SPDX-License-Identifier: MIT
// Encoder interface: counts of a known pose come back as that pose; the 30-sample average.
#include "petmoco/app/encoder_interface.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fakes.hpp"

namespace petmoco::app {
namespace {

using rt::LatestValue;

constexpr double kPi = 3.14159265358979323846;
constexpr std::int64_t kMs = 1'000'000;
using test::sampleAt;

class EncoderInterfaceTest : public ::testing::Test {
 protected:
  kin::StringPlatform platform_ = kin::StringPlatform::proposedGeometry();
};

TEST_F(EncoderInterfaceTest, ConstantPoseComesBackAsEx) {
  // One count is 1/60 mm; docs/kinematics.md: it moves the pose by <= 0.010 mm and
  // <= 0.007 deg, so 0.02 mm and 0.02 deg bound the rounding.
  EncoderInterface ei(platform_);
  const kin::Pose pose = kin::Pose::fromXyzRpyDeg(3.0, -2.0, 1.0, 0.0, 0.0, 2.0);
  control::HeadMeasurement m;
  for (int k = 0; k < 40; ++k) m = ei.process(sampleAt(platform_, pose, k * kMs));
  EXPECT_EQ(m.fk_status, kin::FkStatus::kConverged);
  EXPECT_TRUE(m.filter_ready);
  EXPECT_EQ(m.sequence, 40u);
  EXPECT_NEAR(m.e_x[0], 3.0, 0.02);
  EXPECT_NEAR(m.e_x[1], -2.0, 0.02);
  EXPECT_NEAR(m.e_x[2], 1.0, 0.02);
  EXPECT_NEAR(m.e_x[3], 0.0, 0.02 * kPi / 180.0);
  EXPECT_NEAR(m.e_x[5], 2.0 * kPi / 180.0, 0.02 * kPi / 180.0);
  EXPECT_LT(m.e_xdot.norm(), 1e-9);  // identical counts: zero rates
}

TEST_F(EncoderInterfaceTest, ThirtySampleAverageIsHalfwayFifteenSamplesAfterAStep) {
  // 30 samples at x = 0 then 15 at x = 3 mm: (15 * 0 + 15 * 3) / 30 = 1.5 mm.
  EncoderInterface ei(platform_);
  control::HeadMeasurement m;
  std::int64_t t = 0;
  for (int k = 0; k < 30; ++k) m = ei.process(sampleAt(platform_, kin::Pose{}, t += kMs));
  const kin::Pose step = kin::Pose::fromXyzRpyDeg(3.0, 0.0, 0.0, 0.0, 0.0, 0.0);
  for (int k = 0; k < 15; ++k) m = ei.process(sampleAt(platform_, step, t += kMs));
  EXPECT_NEAR(m.e_x[0], 1.5, 0.01);
  // The raw pose has already arrived.
  EXPECT_NEAR(m.T_ring_helmet.translation_mm.x(), 3.0, 0.02);
}

TEST_F(EncoderInterfaceTest, BoardCountRatesMapThroughTheJacobianToTheTwist) {
  EncoderInterface ei(platform_);
  const kin::Pose pose = kin::Pose::fromXyzRpyDeg(5.0, 0.0, -3.0, 2.0, -1.0, 4.0);
  kin::Vector6 twist;
  twist << 40.0, -20.0, 10.0, 0.1, -0.2, 0.3;  // mm/s, rad/s
  control::EncoderSample s = sampleAt(platform_, pose, kMs);
  s.count_rates_cps = platform_.stringRates(pose, twist) * 60.0;
  s.rates_valid = true;
  const control::HeadMeasurement m = ei.process(s);
  ASSERT_EQ(m.fk_status, kin::FkStatus::kConverged);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(m.twist_raw[i], twist[i], 2e-3 * twist.norm()) << i;
  // First sample: the average of one sample is the sample.
  EXPECT_TRUE(m.e_xdot.isApprox(m.twist_raw));
}

TEST_F(EncoderInterfaceTest, LengthDifferencesGiveTheVelocityWithoutBoardRates) {
  // 50 mm/s in x sampled at 1 kHz; the 30-sample mean of the differences is
  // (L_k - L_{k-30}) / 30 ms, so its quantisation is 1/60 mm / 30 ms = 0.56 mm/s per string.
  EncoderInterface ei(platform_);
  control::HeadMeasurement m;
  for (int k = 0; k < 80; ++k) {
    const kin::Pose p = kin::Pose::fromXyzRpyDeg(-2.0 + 0.05 * k, 0.0, 0.0, 0.0, 0.0, 0.0);
    m = ei.process(sampleAt(platform_, p, k * kMs));
  }
  EXPECT_NEAR(m.e_xdot[0], 50.0, 2.0);
  EXPECT_NEAR(m.e_xdot[1], 0.0, 2.0);
  // The averaged position lags the raw one by (30 - 1) / 2 samples = 14.5 ms = 0.725 mm.
  EXPECT_NEAR(m.T_ring_helmet.translation_mm.x() - m.e_x[0], 0.725, 0.03);
}

TEST_F(EncoderInterfaceTest, FailedForwardKinematicsIsPublishedWithItsStatusAndNotFiltered) {
  EncoderInterface ei(platform_);
  control::HeadMeasurement good;
  for (int k = 0; k < 5; ++k) good = ei.process(sampleAt(platform_, kin::Pose{}, k * kMs));
  control::EncoderSample broken = sampleAt(platform_, kin::Pose{}, 5 * kMs);
  broken.counts = {60000, -60000, 60000, -60000, 60000, -60000};  // +-1 m: no such pose
  const control::HeadMeasurement m = ei.process(broken);
  EXPECT_NE(m.fk_status, kin::FkStatus::kConverged);
  EXPECT_EQ(ei.counters().fk_failures, 1u);
  EXPECT_TRUE(m.e_x.isApprox(good.e_x));
}

TEST_F(EncoderInterfaceTest, RunOncePublishesOnlyWhatWasRead) {
  EncoderInterface ei(platform_);
  test::FakeSource source;
  LatestValue<control::HeadMeasurement> box;
  source.samples.push_back(sampleAt(platform_, kin::Pose{}, kMs));
  source.fail_next = true;
  EXPECT_FALSE(ei.runOnce(source, box));
  EXPECT_EQ(box.published(), 0u);
  EXPECT_TRUE(ei.runOnce(source, box));
  control::HeadMeasurement m;
  ASSERT_TRUE(box.readNew(m));
  EXPECT_EQ(m.t_ns, kMs);
  EXPECT_EQ(ei.counters().read_failures, 1u);
  EXPECT_EQ(ei.counters().published, 1u);
}

// The board's edge-timing velocity is checked against its own counts: consistent rates pass,
// counts frozen under a moving velocity publish a fault (which the safety monitor latches).
TEST_F(EncoderInterfaceTest, CountsThatDisagreeWithTheBoardVelocityArePublishedAsAFault) {
  EncoderInterface ei(platform_);
  kin::Vector6 twist;
  twist << 30.0, 0.0, 0.0, 0.0, 0.0, 0.0;  // mm/s along x
  control::HeadMeasurement m;
  for (int k = 0; k < 60; ++k) {
    const kin::Pose p = kin::Pose::fromXyzRpyDeg(0.03 * k, 0.0, 0.0, 0.0, 0.0, 0.0);
    control::EncoderSample s = sampleAt(platform_, p, k * kMs);
    s.count_rates_cps = platform_.stringRates(p, twist) * 60.0;
    s.rates_valid = true;
    m = ei.process(s);
    ASSERT_EQ(m.fault.reason, control::SafetyReason::kNone) << k;
  }
  // The counts freeze; the board still reports the velocity.
  const kin::Pose frozen = kin::Pose::fromXyzRpyDeg(0.03 * 59, 0.0, 0.0, 0.0, 0.0, 0.0);
  int k = 60;
  for (; k < 120 && m.fault.reason == control::SafetyReason::kNone; ++k) {
    control::EncoderSample s = sampleAt(platform_, frozen, k * kMs);
    s.count_rates_cps = platform_.stringRates(frozen, twist) * 60.0;
    s.rates_valid = true;
    m = ei.process(s);
  }
  EXPECT_EQ(m.fault.reason, control::SafetyReason::kCountRateMismatch);
  EXPECT_LT(k, 100);
  EXPECT_GT(ei.counters().rate_mismatches, 0u);
}

}  // namespace
}  // namespace petmoco::app
