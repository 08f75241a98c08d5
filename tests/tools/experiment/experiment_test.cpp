// SPDX-License-Identifier: MIT
// Short versions of every experiment on both firmwares, checked against bounds that follow from
// the models (not from this run's results): the measurement latency is within one 1 kHz read, the
// moving average delays by (N - 1)/2 samples, the UR3's lag is between its servo lag plus half the
// speedl ramp and one controller cycle more, the coarse lag is at least the filter's delay plus
// the UR5's command and servo delays and below the 100 ms the paper requires, the helmet stays
// inside the 18 mm design clearance.
#include "experiment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "petmoco/control/safety.hpp"
#include "report.hpp"

namespace petmoco::experiment {
namespace {

const Experiment& find(const std::string& name) {
  for (const Experiment& e : registry()) {
    if (e.name == name) return e;
  }
  throw std::runtime_error("no experiment " + name);
}

/// Runs one experiment with the default options (no plots) into the test's folder.
Report run(const std::string& name, cosim::Firmware firmware, double duration_s) {
  Options o;
  o.firmware = firmware;
  o.duration_s = duration_s;
  o.plots = false;
  o.progress = false;
  o.out_dir = std::string(PETMOCO_TEST_OUT) + "/" + cosim::firmwareName(firmware);
  const std::string dir = o.out_dir + "/" + name;
  std::filesystem::create_directories(dir);
  Report report;
  report.begin(name, "", "", name);
  Context ctx(o, dir, report);
  find(name).run(ctx);
  for (const char* f : {"encoder.csv", "ur5.csv", "ur3.csv", "replay.csv", "truth.csv"}) {
    EXPECT_GT(std::filesystem::file_size(dir + "/" + f), 200u) << name << ": " << f;
  }
  return report;
}

class Experiments : public ::testing::TestWithParam<cosim::Firmware> {
 protected:
  void SetUp() override {
    if (GetParam() == cosim::Firmware::kRtl && !cosim::rtlAvailable()) {
      GTEST_SKIP() << "the RTL is not in this build";
    }
  }
  bool rtl() const { return GetParam() == cosim::Firmware::kRtl; }
};

// The Verilated board core runs at about 1 M cycles/s (55 s per simulated second), so each
// experiment runs 0.15 s on the RTL: it must run end to end and log. That the RTL gives the same
// host-side data as the model (tests/sim/cosim: Lab.TheRtlAndTheModelFirmwareGiveIdenticalHostData)
// carries the model's bounds over to it.
constexpr double kRtlSeconds = 0.15;

TEST_P(Experiments, SineLatencyIsWithinOneReadAndTheFilterDelaysByHalfItsWindow) {
  const Report r = run("sine", GetParam(), rtl() ? kRtlSeconds : 2.0);
  if (rtl()) return;
  EXPECT_LE(std::fabs(r.value("sine", "measurement latency")), 1.0);  // ms: one 1 kHz period
  // The displacement error after the shift: within one count of the strings (1/60 mm).
  EXPECT_LE(r.value("sine", "position error after latency correction"), 1.0 / 60.0);
  // The 30-sample moving average at 1 kHz: a group delay of 14.5 ms (+- one read).
  EXPECT_NEAR(r.value("sine", "filter latency"), 14.5, 1.0);
}

TEST_P(Experiments, RampLagIsTheServoLagPlusHalfTheRampUpToOneCycleMore) {
  if (rtl()) {
    // The firmware plays no part in the UR3's lag; the short run checks it runs on the RTL.
    run("ramp", GetParam(), kRtlSeconds);
    return;
  }
  const Report r = run("ramp", GetParam(), 0.0);
  // docs/ur.md: a line waits for the next 8 ms cycle (0..8 ms), then the speedl ramp at
  // a = 10 m/s^2 to 80 mm/s lags by v / 2a = 4 ms and the servo by 4 ms.
  const double lag = r.value("ramp", "UR3 lag, 80 mm/s ramp (least-squares shift)");
  EXPECT_GE(lag, 8.0 - 0.5);
  EXPECT_LE(lag, 16.0 + 0.5);
}

TEST_P(Experiments, ReplayReproducesTheVelocitySpreadWithinTheLagsAmplitudeError) {
  const Report r = run("replay", GetParam(), rtl() ? kRtlSeconds : 3.0);
  if (rtl()) return;
  // A follower with lag tau misses at most |1 - exp(-i w tau)| = 2 sin(w tau / 2) of a component
  // at w: tau <= 16 ms (the ramp's bound) at the 1.7 Hz gait frequency gives 0.17.
  const double bound = 2.0 * std::sin(3.14159265358979 * 1.7 * 0.016);
  for (const char* axis : {"X", "Y", "Z", "Roll", "Pitch", "Yaw"}) {
    const double ratio = r.value("replay", std::string(axis) + " velocity SD, M/D");
    EXPECT_NEAR(ratio, 1.0, bound) << axis;
  }
}

TEST_P(Experiments, CoarseLagAndErrorAreWithinTheDesignsBounds) {
  const Report r = run("coarse", GetParam(), rtl() ? kRtlSeconds : 3.0);
  if (rtl()) return;
  // The helmet stays inside the 18 mm radial clearance of the design (sec. I of the paper).
  EXPECT_LT(r.value("coarse", "x-y tracking error, max"), 18.0);
  // Lag: at least the moving average's 14.5 ms, plus the command's wait for the next UR5 cycle
  // (>= 0) and the servo's 4 ms; at most the 100 ms within which compensation is feasible.
  const double lag = r.value("coarse", "lag, typical (median)");
  EXPECT_GE(lag, 14.5 + 4.0);
  EXPECT_LE(lag, 100.0);
  // The lag budget, stage by stage: the measurement within one 1 kHz read of the truth; the
  // sample the UR5 cycle uses at most one read old; the moving average's (N - 1)/2 = 14.5 ms;
  // the UR5's velocity behind its command by the wait for the next cycle (8 ms), the cycle's
  // hold (half a cycle, 4 ms) and the servo lag (4 ms), plus at most one cycle of speedl ramp
  // (a command step is limited to the acceleration clamp times one cycle).
  EXPECT_LE(std::fabs(r.value("coarse",
                              "lag budget: measurement (raw string pose behind the "
                              "plant's truth)")),
            1.0);
  const double age = r.value("coarse", "lag budget: sample age at the UR5 cycle (the 1 kHz hold)");
  EXPECT_GE(age, 0.0);
  EXPECT_LE(age, 1.0);
  EXPECT_NEAR(r.value("coarse",
                      "lag budget: the 30-sample moving average (filtered e_x behind "
                      "the raw pose)"),
              14.5, 1.0);
  const double robot =
      r.value("coarse", "lag budget: the UR5 (reported TCP velocity behind the commanded twist)");
  EXPECT_GE(robot, 8.0 + 4.0 + 4.0 - 1.0);
  EXPECT_LE(robot, 8.0 + 4.0 + 4.0 + 8.0 + 1.0);
  // The same controller on the input scaled to the paper's statistics keeps the clearance too.
  EXPECT_LT(r.value("coarse", "paper statistics: x-y tracking error, max"), 18.0);
}

INSTANTIATE_TEST_SUITE_P(Firmware, Experiments,
                         ::testing::Values(cosim::Firmware::kModel, cosim::Firmware::kRtl),
                         [](const auto& param_info) {
                           return cosim::firmwareName(param_info.param);
                         });

/// Runs an experiment that logs into subfolders (one per variant) with the default options.
Report runVariants(const std::string& name, double duration_s) {
  Options o;
  o.duration_s = duration_s;
  o.plots = false;
  o.progress = false;
  o.out_dir = std::string(PETMOCO_TEST_OUT) + "/variants";
  const std::string dir = o.out_dir + "/" + name;
  std::filesystem::create_directories(dir);
  Report report;
  report.begin(name, "", "", name);
  Context ctx(o, dir, report);
  find(name).run(ctx);
  return report;
}

// The edge-timing Kalman filter estimates at the sample time: its pose latency is within one
// 1 kHz read, its velocity latency within the 5 ms, at no more velocity noise than the
// moving average, whose pose is delayed by its (N - 1)/2 = 14.5 ms group delay.
TEST(EstimatorExperiment, TheKalmanFilterHasNoDelayAndNoMoreNoiseThanTheMovingAverage) {
  const Report r = runVariants("estimator", 3.0);
  for (const char* in : {"sine", "head"}) {
    const std::string p(in);
    EXPECT_LE(std::fabs(r.value("estimator", p + ": pose latency (KF)")), 1.0) << in;
    EXPECT_LE(std::fabs(r.value("estimator", p + ": velocity latency (KF)")), 5.0) << in;
    EXPECT_LE(r.value("estimator", p + ": velocity noise after own latency, |e| mean ± SD (KF)"),
              r.value("estimator", p + ": velocity noise after own latency, |e| mean ± SD (MA)"))
        << in;
  }
  EXPECT_NEAR(r.value("estimator", "sine: pose latency (MA)"), 14.5, 1.0);
}

// The predictive compensator on the Kalman filter keeps the helmet inside the 18 mm design
// clearance without a safety stop, and its lag stays below the paper's controller's lower bound
// (the moving average's 14.5 ms plus the servo's 4 ms).
TEST(PredictiveExperiment, OursStaysInsideTheClearanceAndLagsLessThanTheFilterDelay) {
  const Report r = runVariants("predictive", 3.0);
  EXPECT_LT(r.value("predictive", "x-y tracking error, max (ours)"), 18.0);
  EXPECT_GT(r.value("predictive", "clearance, minimum (ours)"), 0.0);
  EXPECT_LT(r.value("predictive", "lag, typical (median) (ours)"), 14.5 + 4.0);
  EXPECT_GE(r.value("predictive", "lag, typical (median) (paper method)"), 14.5 + 4.0);
  for (const std::string& n : r.notes("predictive")) {
    EXPECT_EQ(n.find("ours: predictive + Kalman: safety stop"), std::string::npos) << n;
  }
}

// The UR5 loop at 500 Hz over RTDE against 125 Hz over the real-time interface: four loop cycles
// per 8 ms packet, no stop, the helmet inside the 18 mm design clearance; the 500 Hz path's delays
// are a part of the 125 Hz path's (dead time 4 instead of 16 ms, a 2 instead of 8 ms hold), so its
// lag is no longer, within the lag search's 1 ms step; the paper's controller still lags by at
// least the moving average's 14.5 ms plus the servo's 4 ms, the predictive one by less.
TEST(RtdeExperiment, At500HzTheLoopRunsFourTimesAsOftenAndLagsNoMore) {
  const Report r = runVariants("rtde", 3.0);
  for (const char* law : {"coarse", "predictive"}) {
    const std::string slow = std::string(" (") + law + ", 125 Hz rt)";
    const std::string fast = std::string(" (") + law + ", 500 Hz rtde)";
    const double c125 = r.value("rtde", "UR5 loop cycles" + slow);
    const double c500 = r.value("rtde", "UR5 loop cycles" + fast);
    EXPECT_GT(c125, 300.0) << law;
    EXPECT_NEAR(c500, 4.0 * c125, 4.0) << law;
    for (const std::string& v : {slow, fast}) {
      EXPECT_EQ(r.value("rtde", "safety stops" + v), 0.0) << v;
      EXPECT_GT(r.value("rtde", "clearance, minimum" + v), 0.0) << v;
      EXPECT_LT(r.value("rtde", "x-y tracking error, max" + v), 18.0) << v;
    }
    EXPECT_LE(r.value("rtde", "lag, typical (median)" + fast),
              r.value("rtde", "lag, typical (median)" + slow) + 1.0)
        << law;
  }
  EXPECT_GE(r.value("rtde", "lag, typical (median) (coarse, 500 Hz rtde)"), 14.5 + 4.0);
  EXPECT_LT(r.value("rtde", "lag, typical (median) (predictive, 500 Hz rtde)"), 14.5 + 4.0);
}

// A coarse run whose UR5 loop stops early: the plausible rotation envelope narrowed to 2.5 deg,
// which the helmet leaves at about 1.6 s on the shipped trajectory (it stays within 1.3 deg over
// the first second). After the stop the UR5 stands still while the head walks on, so every
// statistic must end at the stop: the report gives its time and why, the x-y error is the logged
// measurement's (encoder.csv) up to it, and no 2 s lag window closes before it.
TEST(CoarseExperiment, TheStatisticsEndAtTheUr5LoopsSafetyStop) {
  Options o;
  o.duration_s = 2.5;
  o.plots = false;
  o.progress = false;
  o.ur5.safety.max_offset_deg = 2.5;
  o.out_dir = std::string(PETMOCO_TEST_OUT) + "/stop";
  const std::string dir = o.out_dir + "/coarse";
  std::filesystem::create_directories(dir);
  Report r;
  r.begin("coarse", "", "", "coarse");
  Context ctx(o, dir, r);
  find("coarse").run(ctx);
  const double end = r.value("coarse", "statistics end");
  ASSERT_TRUE(std::isfinite(end));
  ASSERT_GT(end, 1.2);
  ASSERT_LT(end, 2.3);
  // The loop's stop and the note that says where and why the statistics end.
  const std::string reason = control::toString(control::SafetyReason::kPoseOutOfRange);
  char when[64];
  std::snprintf(when, sizeof when, "t=%.3f s: ", end);
  char ends[64];
  std::snprintf(ends, sizeof ends, "The statistics end at t = %.3f s: ", end);
  bool stop_noted = false, end_noted = false;
  for (const std::string& n : r.notes("coarse")) {
    stop_noted |= n.find(std::string("Safety stop: ") + when + reason) == 0;
    end_noted |= n.find(ends) == 0 && n.find(reason) != std::string::npos;
  }
  EXPECT_TRUE(stop_noted);
  EXPECT_TRUE(end_noted);
  // The x-y error from t = 1 s, recomputed from the logged measurement up to the stop and over
  // the whole run (which the standing still makes larger).
  std::ifstream csv(dir + "/encoder.csv");
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  double upto = 0.0, whole = 0.0;
  while (std::getline(csv, line)) {
    std::vector<double> c;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) c.push_back(std::stod(cell));
    ASSERT_GE(c.size(), 44u);
    // t_s, seq, read_ok, fk_status (0: converged), ..., fk_x_mm (43rd), fk_y_mm.
    if (c[0] < 1.0 || c[2] != 1.0 || c[3] != 0.0) continue;
    const double xy = std::hypot(c[42], c[43]);
    whole = std::max(whole, xy);
    if (c[0] <= end) upto = std::max(upto, xy);
  }
  ASSERT_GT(whole, upto + 1.0) << "the run must go on long enough after the stop to show it";
  EXPECT_NEAR(r.value("coarse", "x-y tracking error, max"), upto, 0.01);
  EXPECT_TRUE(std::isnan(r.value("coarse", "lag, typical (median)")));
  // The scaled run (the same envelope) stops too: its statistics end at its own stop.
  const std::string scaled_stop = "Safety stop (paper statistics): t=";
  double scaled_t = NAN;
  for (const std::string& n : r.notes("coarse")) {
    if (n.rfind(scaled_stop, 0) == 0 && std::isnan(scaled_t)) {
      scaled_t = std::stod(n.substr(scaled_stop.size()));
    }
  }
  ASSERT_TRUE(std::isfinite(scaled_t));
  ASSERT_LT(scaled_t, o.duration_s - 0.2);
  EXPECT_NEAR(r.value("coarse", "paper statistics: statistics end"), scaled_t, 1e-3);
}

TEST(ExperimentRegistry, HoldsThePapersExperimentsInOrder) {
  std::vector<std::string> names;
  for (const Experiment& e : registry()) names.push_back(e.name);
  const std::vector<std::string> expected = {"sine", "ramp", "replay", "coarse"};
  ASSERT_GE(names.size(), expected.size());
  EXPECT_TRUE(std::equal(expected.begin(), expected.end(), names.begin()));
}

}  // namespace
}  // namespace petmoco::experiment
