// SPDX-License-Identifier: MIT
// The lab (petmoco-track --simulate) runs the application's own safety chain: the plausibility
// monitor trips inside its UR5 loop, the stop latches for the rest of the run although the cause
// goes away, and the UR5 that was moving comes to rest. Also: the head trajectory's own rate is
// the replay's rate (not a fixed 60 Hz). And a log that fails mid-run latches the log stop at
// once, as on hardware.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>

#include "petmoco/cosim/lab.hpp"
#include "petmoco/cosim/lab_logger.hpp"
#include "petmoco/error.hpp"
#include "petmoco/kin/pose.hpp"

namespace petmoco::cosim {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// 10 mm at 0.5 Hz along x, sampled at rate_hz.
motion::Trajectory sineHead(double duration_s, double rate_hz) {
  motion::Trajectory tr;
  tr.rate_hz = rate_hz;
  const int n = static_cast<int>(std::lround(duration_s * rate_hz)) + 1;
  for (int i = 0; i <= n; ++i) {
    motion::TrajectorySample s;
    s.t = i / rate_hz;
    const double w = 2 * kPi * 0.5;
    s.pose[0] = 10.0 * std::sin(w * s.t);
    s.velocity[0] = 10.0 * w * std::cos(w * s.t);
    s.acceleration[0] = -10.0 * w * w * std::sin(w * s.t);
    tr.samples.push_back(s);
  }
  return tr;
}

/// Every UR5 cycle after the first stop, and the implied head speed the monitor saw.
struct AfterStop : LabObserver {
  bool seen_stop = false;
  std::int64_t stop_t_ns = -1;
  int speedl_after_stop = 0;
  int cycles_after_stop = 0;
  control::SafetyReason first = control::SafetyReason::kNone;
  double last_tcp_speed = 0.0;
  void onUr5(const Ur5Record& r) override {
    const bool stop = r.cycle->command.kind == control::RobotCommand::Kind::kStop;
    if (!seen_stop && stop && r.cycle->reason != control::SafetyReason::kNone) {
      seen_stop = true;
      stop_t_ns = r.t_ns;
      first = r.cycle->reason;
      return;
    }
    if (seen_stop) {
      ++cycles_after_stop;
      if (!stop) ++speedl_after_stop;
      last_tcp_speed = std::sqrt(r.state->tcp_speed[0] * r.state->tcp_speed[0] +
                                 r.state->tcp_speed[1] * r.state->tcp_speed[1] +
                                 r.state->tcp_speed[2] * r.state->tcp_speed[2]);
    }
  }
};

TEST(LabSafety, PlausibilityStopsInsideTheLabsLoopAndLatchesAfterTheCauseIsGone) {
  LabConfig c;
  c.head = sineHead(6.0, 60.0);
  // The head moves at up to 31 mm/s: a plausibility limit of 20 mm/s is exceeded on every
  // passage through the middle of the sine and met at every turning point (the cause comes and
  // goes twice a second).
  c.ur5.plausibility.max_head_speed_m_s = 0.020;
  Lab lab(c);
  AfterStop obs;
  lab.run(6.0, &obs);
  ASSERT_TRUE(obs.seen_stop);
  EXPECT_EQ(obs.first, control::SafetyReason::kImplausibleHeadMotion);
  EXPECT_EQ(lab.ur5Loop().safety().firstStop().reason,
            control::SafetyReason::kImplausibleHeadMotion);
  EXPECT_TRUE(lab.ur5Loop().stopped());
  // Stopped before the first second is over, then held for the rest (several turning points of
  // the sine at which the implied head speed is far below the limit).
  EXPECT_LT(obs.stop_t_ns, 1'500'000'000);
  EXPECT_GT(obs.cycles_after_stop, 500);
  EXPECT_EQ(obs.speedl_after_stop, 0);
  EXPECT_LT(obs.last_tcp_speed, 1e-6);  // the UR5 is at rest
}

TEST(LabSafety, TheDefaultLimitsDoNotStopThatRun) {
  // The same run with the default limits: the stop above is the limit's, not the lab's.
  LabConfig c;
  c.head = sineHead(3.0, 60.0);
  Lab lab(c);
  AfterStop obs;
  lab.run(3.0, &obs);
  EXPECT_FALSE(obs.seen_stop) << control::toString(obs.first);
  EXPECT_FALSE(lab.ur5Loop().stopped());
}

/// The UR3 holding the helmet: its displacement from the start at 0.5 s and 1.5 s (the sine's
/// extremes), and the replay's steps.
struct Ur3Follow : LabObserver {
  bool have_start = false;
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  double at_0_5_mm = -1.0, at_1_5_mm = -1.0;
  std::uint64_t replay_steps = 0;
  void onReplay(const app::HeadReplayStep&) override { ++replay_steps; }
  void onUr3(const Ur3Record& r) override {
    const Eigen::Vector3d p(r.state->tcp_pose[0], r.state->tcp_pose[1], r.state->tcp_pose[2]);
    if (!have_start) {
      start = p;
      have_start = true;
    }
    const double d_mm = (p - start).norm() * 1e3;
    if (at_0_5_mm < 0.0 && r.t_ns >= 500'000'000) at_0_5_mm = d_mm;
    if (at_1_5_mm < 0.0 && r.t_ns >= 1'500'000'000) at_1_5_mm = d_mm;
  }
};

TEST(LabSafety, TheTrajectorysRateIsTheReplayRate) {
  // The same 0.5 Hz sine sampled at 30, 60 and 120 Hz: the replay steps once per sample (the
  // number of steps in 4 s scales with the rate) and the helmet is at the sine's extremes
  // (10 mm from the start) at 0.5 s and 1.5 s whatever the rate. Replayed at a fixed 60 Hz, the
  // 30 Hz file would run at 1 Hz and be back at the start at those times.
  for (const double rate : {30.0, 60.0, 120.0}) {
    LabConfig c;
    c.head = sineHead(4.0, rate);
    Lab lab(c);
    Ur3Follow obs;
    lab.run(4.0, &obs);
    EXPECT_NEAR(static_cast<double>(obs.replay_steps), 4.0 * rate, 2.0) << rate << " Hz";
    EXPECT_NEAR(obs.at_0_5_mm, 10.0, 2.0) << rate << " Hz";
    EXPECT_NEAR(obs.at_1_5_mm, 10.0, 2.0) << rate << " Hz";
    EXPECT_FALSE(lab.ur5Loop().stopped()) << rate << " Hz";
  }
}

/// The time (s, first column) of the last complete row of a CSV log, or -1.
double lastRowTime(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  std::getline(in, line);  // the header
  while (std::getline(in, line)) {
    if (!in.eof()) last = line;  // a row cut by the size limit has no newline
  }
  return last.empty() ? -1.0 : std::stod(last.substr(0, last.find(',')));
}

/// Files of this process may not grow past `bytes` while it lives (SIGXFSZ ignored, so a write
/// past the limit fails with EFBIG, as on a full disk).
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &saved_);
    old_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit l = saved_;
    l.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &l);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, old_handler_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;

 private:
  rlimit saved_{};
  void (*old_handler_)(int) = nullptr;
};

TEST(LabSafety, ALogThatFailsMidRunLatchesTheLogStopWithinATenthOfASecond) {
  // The log files may grow to 128 KiB: encoder.csv and truth.csv (1 kHz rows) reach it within
  // the first second of a 3 s run. The first failed row or flush latches kLogFailed at the next
  // UR5 cycle, as petmoco-track's hardware log does (rows written, then flushed every 0.1 s):
  // the run is not recorded with holes while the robot keeps moving. (Before, the lab found the
  // failure only at close, after the whole run, and never stopped.)
  const std::string dir = std::string(PETMOCO_TEST_OUT) + "/log_fails_mid_run";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  LabConfig c;
  c.head = sineHead(3.0, 60.0);
  Lab lab(c);
  control::SafetyEvent first;
  bool stopped = false;
  {
    const FileSizeLimit limit(128 * 1024);
    LabLogger log(dir, c.platform);
    lab.run(3.0, &log);
    first = lab.ur5Loop().safety().firstStop();
    stopped = lab.ur5Loop().stopped();
    EXPECT_GT(log.rowsLost(), 0u);
    EXPECT_THROW(log.close(), ConfigError);
  }
  ASSERT_TRUE(stopped) << "the run went on with a failing log";
  EXPECT_EQ(first.reason, control::SafetyReason::kLogFailed) << control::toString(first.reason);
  // The first file to fail: the one whose rows end first.
  double failed_at = 1e9;
  for (const char* f : {"encoder.csv", "truth.csv", "ur5.csv", "ur3.csv", "replay.csv"}) {
    const double t = lastRowTime(dir + "/" + f);
    if (t >= 0.0) failed_at = std::min(failed_at, t);
  }
  ASSERT_LT(failed_at, 2.0) << "the limit was not reached early in the run";
  const double stop_s = static_cast<double>(first.t_ns) * 1e-9;
  // Within the 0.1 s flush period and one UR5 cycle of the last row that reached the file.
  EXPECT_GT(stop_s, failed_at);
  EXPECT_LE(stop_s, failed_at + 0.1 + 0.008 + 0.002) << "rows end at " << failed_at << " s";
}

}  // namespace
}  // namespace petmoco::cosim
