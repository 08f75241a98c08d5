// SPDX-License-Identifier: MIT
// The lab's records as CSV logs.
#include "petmoco/cosim/lab_logger.hpp"

namespace petmoco::cosim {

LabLogger::LabLogger(const std::string& dir, const kin::StringPlatform& platform)
    : cpm_(platform.countsPerMm()),
      encoder_(dir + "/encoder.csv", app::encoderLogHeader()),
      ur5_(dir + "/ur5.csv", app::ur5LogHeader()),
      ur3_(dir + "/ur3.csv", app::robotLogHeader()),
      replay_(dir + "/replay.csv", app::replayLogHeader()),
      truth_(dir + "/truth.csv", app::truthLogHeader()) {}

namespace {
constexpr std::int64_t kFlushPeriodNs = 100'000'000;  // as petmoco-track's hardware log
}  // namespace

void LabLogger::count(bool written) {
  if (!written) ++lost_;
}

void LabLogger::flushAt(std::int64_t t_ns) {
  if (t_ns < next_flush_ns_) return;
  next_flush_ns_ = t_ns + kFlushPeriodNs;
  for (app::CsvFile* f : {&encoder_, &ur5_, &ur3_, &replay_, &truth_}) {
    // A file that fails here has lost what was buffered (its rows were counted as written).
    if (f->ok() && !f->flush()) ++lost_;
  }
}

void LabLogger::onEncoder(const EncoderRecord& r) {
  const bool e = app::logEncoder(encoder_, r.t_ns, r.read_ok, *r.sample, *r.measurement, cpm_);
  const bool t = app::logTruth(truth_, r.t_ns, r.truth, r.truth_twist, r.truth_lengths);
  count(e);
  count(t);
  flushAt(r.t_ns);
}

void LabLogger::onUr5(const Ur5Record& r) {
  control::RobotState s;
  app::UrRobotIo::convert(*r.state, s);
  s.t_ns = r.t_ns;
  s.sequence = r.cycle->robot_sequence;
  count(app::logUr5(ur5_, *r.cycle, s, r.sent));
}

void LabLogger::onUr3(const Ur3Record& r) {
  control::RobotState s;
  app::UrRobotIo::convert(*r.state, s);
  s.t_ns = r.t_ns;
  s.sequence = ++ur3_seq_;
  count(app::logRobot(ur3_, r.t_ns, s));
}

void LabLogger::onReplay(const app::HeadReplayStep& s) { count(app::logReplay(replay_, s)); }

void LabLogger::close() {
  for (app::CsvFile* f : {&encoder_, &ur5_, &ur3_, &replay_, &truth_}) f->close();
}

}  // namespace petmoco::cosim
