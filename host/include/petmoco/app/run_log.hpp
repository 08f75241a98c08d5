// SPDX-License-Identifier: MIT
// The CSV logs of a run, one schema for the lock-step simulation and for hardware
// (docs/experiments.md, "Logs"): encoder.csv (1 kHz), ur5.csv (125 Hz), robot streams such as
// ur3.csv (125 Hz), replay.csv (the replay steps). Units are in the column names.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "petmoco/app/head_replay_loop.hpp"
#include "petmoco/app/ur5_loop.hpp"
#include "petmoco/control/io.hpp"

namespace petmoco::app {

/// One CSV row being built: numbers with a fixed number of decimals (std::to_chars, no locale),
/// integers and words, comma-separated. Fixed storage; a row longer than it is cut (and flagged).
class CsvRow {
 public:
  CsvRow& num(double value, int decimals);
  CsvRow& integer(long long value);
  CsvRow& word(const char* text);
  /// Six values: the first three with `linear` decimals, the last three with `angular`.
  CsvRow& six(const double* v, int linear, int angular);
  const char* data() const noexcept { return buf_; }
  std::size_t size() const noexcept { return n_; }
  bool overflow() const noexcept { return overflow_; }
  std::size_t fields() const noexcept { return fields_; }

 private:
  void separator();
  CsvRow& text(const char* t);  // no separator
  char buf_[2048];
  std::size_t n_ = 0;
  std::size_t fields_ = 0;
  bool overflow_ = false;
};

/// One CSV file: created with its header line, rows appended, every write checked.
class CsvFile {
 public:
  /// @throws ConfigError naming the path if it cannot be created or the header not written
  ///         (the header is flushed: a full disk fails here).
  CsvFile(const std::string& path, const std::string& header);
  ~CsvFile();
  CsvFile(const CsvFile&) = delete;
  CsvFile& operator=(const CsvFile&) = delete;

  /// One row (printf format, no newline). False once any write has failed; then no more rows are
  /// written and close() reports it.
  bool row(const char* format, ...) __attribute__((format(printf, 2, 3)));
  /// One built row (its field count must match the header's; a mismatch is a failed write).
  bool write(const CsvRow& row);
  std::size_t columns() const noexcept { return columns_; }
  /// Flushes what is buffered to the file. False (and ok() false) if it or an earlier write
  /// failed.
  bool flush();
  /// Flushes and closes. @throws ConfigError naming the path if a write, the flush or the close
  /// failed. Later calls do nothing.
  void close();
  bool ok() const noexcept { return ok_; }
  std::uint64_t rows() const noexcept { return rows_; }
  const std::string& path() const noexcept { return path_; }

 private:
  void fail(const std::string& why);
  std::string path_;
  std::FILE* file_ = nullptr;
  bool ok_ = true;
  std::string why_;  ///< the first failure
  std::uint64_t rows_ = 0;
  std::size_t columns_ = 0;
};

/// encoder.csv: every 1 kHz cycle of the encoder interface.
const std::string& encoderLogHeader();
/// `counts_per_mm` converts the board's count rates to string rates.
bool logEncoder(CsvFile& file, std::int64_t t_ns, bool read_ok,
                const control::EncoderSample& sample, const control::HeadMeasurement& m,
                const kin::Vector6& counts_per_mm);

/// ur5.csv: every UR5 cycle (the state used, equation 1's terms, the command).
const std::string& ur5LogHeader();
bool logUr5(CsvFile& file, const Ur5Cycle& cycle, const control::RobotState& robot, bool sent);

/// A robot's real-time stream (ur3.csv): its reported TCP pose and speed.
const std::string& robotLogHeader();
bool logRobot(CsvFile& file, std::int64_t t_ns, const control::RobotState& robot);

/// replay.csv: every replay step of the UR3.
const std::string& replayLogHeader();
bool logReplay(CsvFile& file, const HeadReplayStep& step);

/// truth.csv (simulation only): the plant's exact helmet pose in the ring frame at each encoder
/// cycle, its twist and the string lengths.
const std::string& truthLogHeader();
bool logTruth(CsvFile& file, std::int64_t t_ns, const kin::Pose& T_ring_helmet,
              const kin::Vector6& twist, const kin::Vector6& lengths_mm);

/// The names of a six-vector's columns: prefix_x/_y/_z then prefix_rx/_ry/_rz (rotation vector) or
/// _wx/_wy/_wz (angular velocity), with the units given.
std::string sixColumns(const std::string& prefix, const char* linear_unit, const char* angular_unit,
                       bool rotation_vector);

}  // namespace petmoco::app
