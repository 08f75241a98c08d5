// SPDX-License-Identifier: MIT
// Small text helpers shared by the motion readers.
#include "text_util.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>

#include "petmoco/error.hpp"

namespace petmoco::motion::detail {

std::vector<std::string> split(std::string line, char sep) {
  if (!line.empty() && line.back() == '\r') {
    line.pop_back();
  }
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t at = line.find(sep, start);
    if (at == std::string::npos) {
      out.push_back(line.substr(start));
      break;
    }
    out.push_back(line.substr(start, at - start));
    start = at + 1;
  }
  return out;
}

std::string trim(const std::string& s) {
  std::size_t b = 0;
  std::size_t e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) {
    ++b;
  }
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) {
    --e;
  }
  return s.substr(b, e - b);
}

bool parseNumber(const std::string& text, double& out) {
  const std::string s = trim(text);
  if (s.empty() || s == "nan" || s == "NaN" || s == "NAN") {
    out = std::nan("");
    return true;
  }
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) {
    return false;
  }
  out = v;
  return true;
}

std::string frameGapMessage(int previous, int frame) {
  const long long expected = static_cast<long long>(previous) + 1;
  if (frame > expected) {
    return "frame number jumps from " + std::to_string(previous) + " to " + std::to_string(frame) +
           " (" + std::to_string(static_cast<long long>(frame) - expected) +
           " frames missing; fill the gap in the capture software or cut the file)";
  }
  return "frame number " + std::to_string(frame) + " follows " + std::to_string(previous) +
         " (frames must be consecutive)";
}

std::string UniformFrames::add(int frame, double t_s) {
  const std::size_t k = count_++;
  if (k == 0) {
    first_frame_ = previous_frame_ = frame;
  } else {
    if (static_cast<long long>(frame) != static_cast<long long>(previous_frame_) + 1) {
      return frameGapMessage(previous_frame_, frame);
    }
    previous_frame_ = frame;
  }
  if (std::isnan(t_s)) return {};
  if (!have_time_) {
    // The first timed frame fixes the time origin of the grid.
    first_t_ = t_s - static_cast<double>(k) / rate_hz_;
    have_time_ = true;
    return {};
  }
  const double period = 1.0 / rate_hz_;
  const double expected = first_t_ + static_cast<double>(k) * period;
  if (!(std::abs(t_s - expected) <= 0.1 * period)) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "time %.6f s of frame %d is not on the uniform %.6g Hz grid (expected %.6f s): "
                  "a gap or non-uniform sampling; resample the file first",
                  t_s, frame, rate_hz_, expected);
    return buf;
  }
  return {};
}

double snapRate(double rate_hz) {
  const double r = std::round(rate_hz);
  return (r > 0 && std::abs(rate_hz - r) <= 1e-3 * r) ? r : rate_hz;
}

CsvRows::CsvRows(const std::string& path, std::string what)
    : in_(path), path_(path), what_(std::move(what)) {
  if (!in_) {
    throw ConfigError(path_ + ": cannot open the " + what_ + " file");
  }
}

bool CsvRows::next(std::vector<std::string>& fields) {
  std::string line;
  while (std::getline(in_, line)) {
    ++line_no_;
    const std::string t = trim(line);
    if (!t.empty() && t[0] != '#') {
      fields = split(line, ',');
      return true;
    }
  }
  return false;
}

void CsvRows::fail(int line, const std::string& field, const std::string& why) const {
  throw ConfigError(path_ + ": " + what_ + " line " + std::to_string(line) + ", " + field + ": " +
                    why);
}

void CsvRows::requireWidth(const std::vector<std::string>& fields, std::size_t header_width) const {
  if (fields.size() != header_width) {
    fail(line_no_, "row",
         std::to_string(fields.size()) + " fields, the header has " + std::to_string(header_width));
  }
}

}  // namespace petmoco::motion::detail
