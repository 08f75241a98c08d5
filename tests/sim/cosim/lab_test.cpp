// SPDX-License-Identifier: MIT
// The lock-step lab: the compensation on the real plant (ursim robots, strings, firmware, board
// client), a causal schedule, the measurement against the plant's truth, determinism for a seed,
// and identical host-side data from the model and the RTL firmware.
#include "petmoco/cosim/lab.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "petmoco/cosim/lab_logger.hpp"
#include "petmoco/kin/pose.hpp"

namespace petmoco::cosim {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// 10 mm at 0.5 Hz along x and 3 deg at 0.3 Hz in yaw, sampled at 60 Hz.
motion::Trajectory sineHead(double duration_s) {
  motion::Trajectory tr;
  tr.rate_hz = 60.0;
  for (int i = 0; i <= static_cast<int>(duration_s * 60.0) + 1; ++i) {
    motion::TrajectorySample s;
    s.t = i / 60.0;
    const double w = 2 * kPi * 0.5, wr = 2 * kPi * 0.3;
    s.pose[0] = 10.0 * std::sin(w * s.t);
    s.velocity[0] = 10.0 * w * std::cos(w * s.t);
    s.acceleration[0] = -10.0 * w * w * std::sin(w * s.t);
    s.pose[5] = 3.0 * std::sin(wr * s.t);
    s.velocity[5] = 3.0 * wr * std::cos(wr * s.t);
    s.acceleration[5] = -3.0 * wr * wr * std::sin(wr * s.t);
    tr.samples.push_back(s);
  }
  return tr;
}

/// The helmet-ring residual (the plant's truth) after the start-up.
struct Residual : LabObserver {
  double sum_sq = 0.0, max_mm = 0.0, max_fk_error_mm = 0.0;
  int n = 0;
  void onEncoder(const EncoderRecord& r) override {
    if (r.t_ns < 2'000'000'000) return;
    const double e = r.truth.translation_mm.norm();
    sum_sq += e * e;
    max_mm = std::fmax(max_mm, e);
    ++n;
    max_fk_error_mm =
        std::fmax(max_fk_error_mm,
                  (r.measurement->T_ring_helmet.translation_mm - r.truth.translation_mm).norm());
  }
  double rms() const { return std::sqrt(sum_sq / n); }
};

LabConfig config(bool compensate, double duration_s) {
  LabConfig c;
  c.head = sineHead(duration_s);
  c.compensate = compensate;
  return c;
}

TEST(Lab, CompensationShrinksTheHelmetRingMotionWithoutStopping) {
  Residual off, on;
  Lab a(config(false, 6.0));
  a.run(6.0, &off);
  Lab b(config(true, 6.0));
  b.run(6.0, &on);
  // Uncompensated: the UR3's reproduction of the 10 mm sine (RMS 10/sqrt(2) over whole periods).
  EXPECT_NEAR(off.rms(), 10.0 / std::sqrt(2.0), 0.4);
  EXPECT_FALSE(b.ur5Loop().stopped());
  // A loop that follows with a lag tau leaves |1 - exp(-i w tau)| = 2 sin(w tau / 2) of a sine:
  // with tau = 100 ms (above the paper's worst 80 ms) at 0.5 Hz that is 0.31 of the motion.
  EXPECT_LT(on.rms(), 2.0 * std::sin(kPi * 0.5 * 0.1) * off.rms()) << on.rms() << " mm RMS";
  EXPECT_LT(on.max_mm, off.max_mm);
  for (const Lab* lab : {&a, &b}) {
    EXPECT_EQ(lab->stats().lines_past_horizon, 0u);  // the schedule is causal
    EXPECT_EQ(lab->stats().read_failures, 0u);
    EXPECT_EQ(lab->stats().wedged, 0u);
    EXPECT_EQ(lab->stats().encoder_cycles, 6000u);
    EXPECT_EQ(lab->stats().ur5_cycles, 750u);  // one packet every 8 ms from its phase
    EXPECT_GT(lab->stats().string_edges, 1000u);
  }
  // The strings measure the relative pose to their quantization (1/60 mm per string, through the
  // kinematics' conditioning: a few counts' worth at most).
  EXPECT_LT(on.max_fk_error_mm, 5.0 / 60.0);
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs a lab for duration_s with its logs in dir.
LabStats runLogged(const LabConfig& c, double duration_s, const std::string& dir) {
  std::filesystem::create_directories(dir);
  Lab lab(c);
  LabLogger log(dir, c.platform);
  lab.run(duration_s, &log);
  log.close();
  return lab.stats();
}

void expectSameLogs(const std::string& a, const std::string& b) {
  for (const char* f : {"encoder.csv", "ur5.csv", "ur3.csv", "replay.csv", "truth.csv"}) {
    const std::string x = slurp(a + "/" + f), y = slurp(b + "/" + f);
    EXPECT_GT(x.size(), 100u) << f;
    EXPECT_TRUE(x == y) << f << " differs between " << a << " and " << b;
  }
}

const std::string kOut = PETMOCO_TEST_OUT;

TEST(Lab, TheSameSeedGivesTheSameRunAndAnotherSeedAnother) {
  LabConfig c = config(true, 1.0);
  runLogged(c, 0.6, kOut + "/seed1a");
  runLogged(c, 0.6, kOut + "/seed1b");
  expectSameLogs(kOut + "/seed1a", kOut + "/seed1b");
  c.seed = 2;
  runLogged(c, 0.6, kOut + "/seed2");
  EXPECT_NE(slurp(kOut + "/seed1a/ur5.csv"), slurp(kOut + "/seed2/ur5.csv"));
}

TEST(Lab, TheRtlAndTheModelFirmwareGiveIdenticalHostData) {
  if (!rtlAvailable()) GTEST_SKIP() << "the RTL is not in this build";
  LabConfig c = config(true, 1.0);
  c.seed = 7;
  const LabStats m = runLogged(c, 0.15, kOut + "/model");
  c.firmware = Firmware::kRtl;
  const LabStats r = runLogged(c, 0.15, kOut + "/rtl");
  expectSameLogs(kOut + "/model", kOut + "/rtl");
  EXPECT_EQ(m.string_edges, r.string_edges);
  EXPECT_GT(m.ur5_cycles, 10u);
}

}  // namespace
}  // namespace petmoco::cosim
