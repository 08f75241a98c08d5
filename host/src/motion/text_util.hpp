// SPDX-License-Identifier: MIT
// Small text helpers shared by the motion readers (internal).
#pragma once

#include <cstddef>
#include <fstream>
#include <string>
#include <vector>

namespace petmoco::motion::detail {

/// Splits on `sep`, keeping empty fields; strips a trailing '\r' from the line first.
std::vector<std::string> split(std::string line, char sep);
/// Removes leading and trailing blanks (space, tab, CR).
std::string trim(const std::string& s);
/// Parses a finite-or-NaN double; empty or "nan" gives NaN. Returns false if `s` is not a number.
bool parseNumber(const std::string& s, double& out);
/// Snaps a rate to the nearest integer Hz when within 0.1 %.
double snapRate(double rate_hz);

/// Largest frame and marker counts a file may declare (a day at 1 kHz; far more markers than any
/// capture uses), so that a count read from a file is checked before it sizes anything.
inline constexpr std::size_t kMaxFrames = 100'000'000;
inline constexpr std::size_t kMaxMarkers = 100'000;
/// Largest marker coordinate accepted (mm): 10 km, beyond every capture volume.
inline constexpr double kMaxCoordinateMm = 1e7;

/// "frame number jumps from A to B (...)" for a non-consecutive frame number.
std::string frameGapMessage(int previous, int frame);

/// Checks that frames are consecutive and their times uniform: frame k (counted from the first)
/// must be first + k and, when its time is known (not NaN), lie within 10 % of a period of
/// t_first + k / rate (the times in files are rounded, e.g. to 1 ms at 60 Hz).
class UniformFrames {
 public:
  explicit UniformFrames(double rate_hz) : rate_hz_(rate_hz) {}
  /// Empty if the frame fits, else why not.
  std::string add(int frame, double t_s);

 private:
  double rate_hz_;
  std::size_t count_ = 0;
  int first_frame_ = 0;
  int previous_frame_ = 0;
  double first_t_ = 0.0;
  bool have_time_ = false;
};

/// A CSV file read row by row, as the marker and trajectory readers read theirs: blank lines and
/// '#' comments skipped, fields split on ',', errors that name the file, the line and the field
/// ("<path>: <what> line N, <field>: <why>", a petmoco::ConfigError).
class CsvRows {
 public:
  /// Opens `path`. @throws ConfigError "<path>: cannot open the <what> file".
  CsvRows(const std::string& path, std::string what);
  /// The next row that is neither blank nor a comment; false at the end of the file.
  bool next(std::vector<std::string>& fields);
  /// The number of the line read last (every line counts, also skipped ones; 0 before the first).
  int line() const { return line_no_; }
  /// @throws ConfigError naming line `line`, `field` and `why`.
  [[noreturn]] void fail(int line, const std::string& field, const std::string& why) const;
  /// A row whose field count is not the header's fails (at the line read last).
  void requireWidth(const std::vector<std::string>& fields, std::size_t header_width) const;

 private:
  std::ifstream in_;
  std::string path_, what_;
  int line_no_ = 0;
};

}  // namespace petmoco::motion::detail
