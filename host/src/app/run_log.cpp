// SPDX-License-Identifier: MIT
// The CSV logs of a run.
#include "petmoco/app/run_log.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdarg>
#include <cstring>

#include "petmoco/error.hpp"
#include "petmoco/kin/pose.hpp"

namespace petmoco::app {
namespace {

std::string numbered(const char* prefix, const char* unit) {
  std::string s;
  for (int i = 1; i <= kin::kNumStrings; ++i) {
    s += ",";
    s += prefix;
    s += std::to_string(i);
    s += "_";
    s += unit;
  }
  return s;
}

std::string makeEncoderHeader() {
  return "t_s,seq,read_ok,fk_status,fk_iterations,board_time_s" + numbered("c", "counts") +
         numbered("l", "mm") + numbered("v", "mm_s") + numbered("a", "mm_s2") +
         numbered("p", "mm_s") + numbered("ld", "mm_s") + sixColumns("fk", "mm", "rad", true) +
         sixColumns("tw", "mm_s", "rad_s", false) + sixColumns("ex", "mm", "rad", true) +
         sixColumns("exd", "mm_s", "rad_s", false) + ",filter_ready";
}
std::string makeUr5Header() {
  return "t_s,robot_seq,meas_seq,meas_age_ms,sent" + sixColumns("tcp", "m", "rad", true) +
         sixColumns("tcpv", "m_s", "rad_s", false) + sixColumns("ex", "m", "rad", true) +
         sixColumns("exd", "m_s", "rad_s", false) + sixColumns("xdm", "m_s", "rad_s", false) +
         ",k_e_t,k_e_r,command" + sixColumns("cmd", "m_s", "rad_s", false) + ",clearance_mm,reason";
}
std::string makeRobotHeader() {
  return "t_s,seq,ready" + sixColumns("tcp", "m", "rad", true) +
         sixColumns("tcpv", "m_s", "rad_s", false);
}
std::string makeReplayHeader() {
  return "t_s,step,fresh,sent" + sixColumns("xd", "m", "rad", true) +
         sixColumns("xdd", "m_s", "rad_s", false) + sixColumns("xm", "m", "rad", true) +
         sixColumns("xmd", "m_s", "rad_s", false) + sixColumns("e", "m", "rad", true) + ",command" +
         sixColumns("cmd", "m_s", "rad_s", false);
}
std::string makeTruthHeader() {
  return "t_s" + sixColumns("x", "mm", "rad", true) + sixColumns("tw", "mm_s", "rad_s", false) +
         numbered("l", "mm");
}

const char* commandName(control::RobotCommand::Kind k) {
  switch (k) {
    case control::RobotCommand::Kind::kSpeedl:
      return "speedl";
    case control::RobotCommand::Kind::kStop:
      return "stop";
    case control::RobotCommand::Kind::kNone:
      break;
  }
  return "none";
}

double seconds(std::int64_t t_ns) { return static_cast<double>(t_ns) * 1e-9; }

/// A pose as x, y, z (scaled) and a rotation vector.
struct PoseCols {
  double v[6];
  PoseCols(const Eigen::Vector3d& p, const Eigen::Matrix3d& R, double scale) {
    const Eigen::Vector3d w = kin::logSo3(R);
    for (int i = 0; i < 3; ++i) {
      v[i] = scale * p[i];
      v[3 + i] = w[i];
    }
  }
};

}  // namespace

const std::string& encoderLogHeader() {
  static const std::string h = makeEncoderHeader();
  return h;
}
const std::string& ur5LogHeader() {
  static const std::string h = makeUr5Header();
  return h;
}
const std::string& robotLogHeader() {
  static const std::string h = makeRobotHeader();
  return h;
}
const std::string& replayLogHeader() {
  static const std::string h = makeReplayHeader();
  return h;
}
const std::string& truthLogHeader() {
  static const std::string h = makeTruthHeader();
  return h;
}

std::string sixColumns(const std::string& prefix, const char* linear_unit, const char* angular_unit,
                       bool rotation_vector) {
  std::string s;
  static constexpr const char* kLinear[3] = {"x", "y", "z"};
  static constexpr const char* kRotation[3] = {"rx", "ry", "rz"};
  static constexpr const char* kAngular[3] = {"wx", "wy", "wz"};
  for (const char* a : kLinear) s += "," + prefix + "_" + a + "_" + linear_unit;
  for (const char* a : rotation_vector ? kRotation : kAngular) {
    s += "," + prefix + "_" + a + "_" + angular_unit;
  }
  return s;
}

void CsvRow::separator() {
  if (fields_++ > 0) {
    if (n_ + 1 < sizeof buf_) {
      buf_[n_++] = ',';
    } else {
      overflow_ = true;
    }
  }
}

CsvRow& CsvRow::num(double value, int decimals) {
  separator();
  if (!std::isfinite(value)) return text(std::isnan(value) ? "nan" : value > 0 ? "inf" : "-inf");
  const auto r =
      std::to_chars(buf_ + n_, buf_ + sizeof buf_ - 1, value, std::chars_format::fixed, decimals);
  if (r.ec != std::errc()) {
    overflow_ = true;
  } else {
    n_ = static_cast<std::size_t>(r.ptr - buf_);
  }
  return *this;
}

CsvRow& CsvRow::integer(long long value) {
  separator();
  const auto r = std::to_chars(buf_ + n_, buf_ + sizeof buf_ - 1, value);
  if (r.ec != std::errc()) {
    overflow_ = true;
  } else {
    n_ = static_cast<std::size_t>(r.ptr - buf_);
  }
  return *this;
}

CsvRow& CsvRow::text(const char* t) {
  const std::size_t len = std::strlen(t);
  if (n_ + len + 1 > sizeof buf_) {
    overflow_ = true;
    return *this;
  }
  std::memcpy(buf_ + n_, t, len);
  n_ += len;
  return *this;
}

CsvRow& CsvRow::word(const char* t) {
  separator();
  return text(t);
}

CsvRow& CsvRow::six(const double* v, int linear, int angular) {
  for (int i = 0; i < 6; ++i) num(v[i], i < 3 ? linear : angular);
  return *this;
}

CsvFile::CsvFile(const std::string& path, const std::string& header)
    : path_(path),
      columns_(static_cast<std::size_t>(std::count(header.begin(), header.end(), ',')) + 1) {
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    throw ConfigError("cannot create " + path + ": " + std::strerror(errno));
  }
  // The header reaches the file now: a full disk or an unwritable device fails here, before
  // anything runs, not at the end.
  if (std::fprintf(file_, "%s\n", header.c_str()) < 0 || std::fflush(file_) != 0) {
    std::fclose(file_);
    file_ = nullptr;
    throw ConfigError("cannot write " + path + ": " + std::strerror(errno));
  }
}

CsvFile::~CsvFile() {
  if (file_ != nullptr) std::fclose(file_);
}

bool CsvFile::row(const char* format, ...) {
  if (!ok_ || file_ == nullptr) return false;
  va_list args;
  va_start(args, format);
  const int n = std::vfprintf(file_, format, args);
  va_end(args);
  if (n < 0 || std::fputc('\n', file_) == EOF) {
    fail(std::strerror(errno));
    return false;
  }
  ++rows_;
  return true;
}

bool CsvFile::write(const CsvRow& r) {
  if (!ok_ || file_ == nullptr) return false;
  if (r.overflow() || r.fields() != columns_) {
    // A value too long for the row (1e305 printed in full), or a row of the wrong width.
    fail(r.overflow() ? "a row did not fit its buffer (a value out of range?)"
                      : "a row had " + std::to_string(r.fields()) + " fields, the header " +
                            std::to_string(columns_));
    return false;
  }
  if (std::fwrite(r.data(), 1, r.size(), file_) != r.size() || std::fputc('\n', file_) == EOF) {
    fail(std::strerror(errno));
    return false;
  }
  ++rows_;
  return true;
}

bool CsvFile::flush() {
  if (file_ == nullptr) return ok_;
  if (std::fflush(file_) != 0) fail(std::strerror(errno));
  return ok_;
}

void CsvFile::fail(const std::string& why) {
  if (ok_) why_ = why;  // the first failure is the one that explains the rest
  ok_ = false;
}

void CsvFile::close() {
  if (file_ == nullptr) return;
  const bool flushed = std::fflush(file_) == 0;
  if (!flushed) fail(std::strerror(errno));
  const bool closed = std::fclose(file_) == 0;
  if (!closed) fail(std::strerror(errno));
  file_ = nullptr;
  if (!ok_) {
    throw ConfigError("writing " + path_ + " failed (" + std::to_string(rows_) +
                      " rows written): " + why_);
  }
}

bool logEncoder(CsvFile& f, std::int64_t t_ns, bool read_ok, const control::EncoderSample& s,
                const control::HeadMeasurement& m, const kin::Vector6& cpm) {
  const PoseCols fk(m.T_ring_helmet.translation_mm, m.T_ring_helmet.rotation, 1.0);
  CsvRow r;
  r.num(seconds(t_ns), 6).integer(static_cast<long long>(m.sequence)).integer(read_ok ? 1 : 0);
  r.integer(static_cast<int>(m.fk_status)).integer(m.fk_iterations).num(s.board_time_s, 9);
  for (int i = 0; i < 6; ++i) r.integer(s.counts[static_cast<std::size_t>(i)]);
  for (int i = 0; i < 6; ++i) r.num(m.lengths_mm[i], 5);
  for (int i = 0; i < 6; ++i) r.num(s.count_rates_cps[i] / cpm[i], 4);
  for (int i = 0; i < 6; ++i) r.num(s.count_accel_cps2[i] / cpm[i], 2);
  for (int i = 0; i < 6; ++i) r.num(s.predicted_rates_cps[i] / cpm[i], 4);
  for (int i = 0; i < 6; ++i) r.num(m.rates_mm_s[i], 4);
  r.six(fk.v, 5, 7).six(m.twist_raw.data(), 4, 6).six(m.e_x.data(), 5, 7);
  r.six(m.e_xdot.data(), 4, 6).integer(m.filter_ready ? 1 : 0);
  return f.write(r);
}

bool logUr5(CsvFile& f, const Ur5Cycle& c, const control::RobotState& robot, bool sent) {
  const PoseCols tcp(robot.tcp.p_m, robot.tcp.rotation, 1.0);
  CsvRow r;
  r.num(seconds(c.t_ns), 6).integer(static_cast<long long>(c.robot_sequence));
  r.integer(static_cast<long long>(c.measurement_sequence));
  r.num(static_cast<double>(c.measurement_age_ns) * 1e-6, 3).integer(sent ? 1 : 0);
  r.six(tcp.v, 7, 6).six(robot.tcp_twist.data(), 6, 6).six(c.terms.e_x.data(), 7, 6);
  r.six(c.terms.e_xdot.data(), 6, 6).six(c.terms.xdot_m.data(), 6, 6);
  r.num(c.terms.k_e_t, 5).num(c.terms.k_e_r, 5).word(commandName(c.command.kind));
  r.six(c.command.twist.data(), 6, 6).num(c.clearance_mm, 3).word(control::toString(c.reason));
  return f.write(r);
}

bool logRobot(CsvFile& f, std::int64_t t_ns, const control::RobotState& robot) {
  const PoseCols tcp(robot.tcp.p_m, robot.tcp.rotation, 1.0);
  CsvRow r;
  r.num(seconds(t_ns), 6).integer(static_cast<long long>(robot.sequence));
  r.integer(robot.ready ? 1 : 0).six(tcp.v, 7, 6).six(robot.tcp_twist.data(), 6, 6);
  return f.write(r);
}

bool logReplay(CsvFile& f, const HeadReplayStep& s) {
  const PoseCols xd(s.desired.pose.p_m, s.desired.pose.rotation, 1.0);
  const PoseCols xm(s.state.tcp.p_m, s.state.tcp.rotation, 1.0);
  CsvRow r;
  r.num(seconds(s.t_ns), 6).integer(static_cast<long long>(s.step)).integer(s.fresh ? 1 : 0);
  r.integer(s.sent ? 1 : 0).six(xd.v, 7, 6).six(s.desired.twist.data(), 6, 6).six(xm.v, 7, 6);
  r.six(s.state.tcp_twist.data(), 6, 6).six(s.terms.e_x.data(), 7, 6);
  r.word(commandName(s.command.kind)).six(s.command.twist.data(), 6, 6);
  return f.write(r);
}

bool logTruth(CsvFile& f, std::int64_t t_ns, const kin::Pose& T, const kin::Vector6& tw,
              const kin::Vector6& l) {
  const PoseCols x(T.translation_mm, T.rotation, 1.0);
  CsvRow r;
  r.num(seconds(t_ns), 6).six(x.v, 5, 7).six(tw.data(), 4, 6);
  for (int i = 0; i < 6; ++i) r.num(l[i], 5);
  return f.write(r);
}

}  // namespace petmoco::app
