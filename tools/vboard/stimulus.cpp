// SPDX-License-Identifier: MIT
// Encoder stimulus of the virtual board: sines, CSV trajectories, and the per-cycle line driver.
#include "stimulus.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

#include "petmoco/error.hpp"

namespace petmoco::vboard {
namespace {

Lengths spread(const std::vector<double>& values, const char* what) {
  if (values.empty() || values.size() > static_cast<std::size_t>(kChannels)) {
    throw ConfigError(std::string("stimulus: ") + what + " needs 1 to 8 values");
  }
  Lengths out{};
  for (std::size_t k = 0; k < out.size(); ++k) {
    const double v = values[std::min(k, values.size() - 1)];
    if (!std::isfinite(v)) throw ConfigError(std::string("stimulus: ") + what + " is not finite");
    out[k] = v;
  }
  return out;
}

}  // namespace

SineStimulus::SineStimulus(const std::vector<double>& amplitudes_mm,
                           const std::vector<double>& frequencies_hz, double nominal_mm,
                           double range_mm)
    : amp_(spread(amplitudes_mm, "amplitude list")),
      freq_(spread(frequencies_hz, "frequency list")),
      nominal_(nominal_mm) {
  if (!std::isfinite(nominal_mm)) throw ConfigError("stimulus: nominal length is not finite");
  for (std::size_t k = 0; k < amp_.size(); ++k) {
    const double a = std::fabs(amp_[k]);
    if (!(nominal_mm - a >= 0.0 && nominal_mm + a <= range_mm)) {
      throw ConfigError("stimulus: channel " + std::to_string(k + 1) + " swings " +
                        std::to_string(nominal_mm - a) + " .. " + std::to_string(nominal_mm + a) +
                        " mm, outside the string range 0 .. " + std::to_string(range_mm) + " mm");
    }
  }
}

void SineStimulus::lengthsAt(double t_s, Lengths& out_mm) const {
  for (std::size_t k = 0; k < out_mm.size(); ++k) {
    out_mm[k] = nominal_ + amp_[k] * std::sin(2.0 * M_PI * freq_[k] * t_s);
  }
}

void SineStimulus::ratesAt(double t_s, Lengths& out_mm_s) const {
  for (std::size_t k = 0; k < out_mm_s.size(); ++k) {
    const double w = 2.0 * M_PI * freq_[k];
    out_mm_s[k] = amp_[k] * w * std::cos(w * t_s);
  }
}

TrajectoryStimulus::TrajectoryStimulus(const std::string& path, double range_mm) {
  std::ifstream in(path);
  if (!in) throw ConfigError("trajectory " + path + ": cannot open");
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const char c = line[first];
    const bool numeric = (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.';
    if (!numeric) {
      if (t_.empty()) continue;  // header
      throw ConfigError("trajectory " + path + ":" + std::to_string(line_no) + ": not a number");
    }
    std::array<double, kChannels + 1> v{};
    std::size_t n = 0;
    const char* p = line.c_str();
    while (true) {
      char* end = nullptr;
      const double x = std::strtod(p, &end);
      if (end == p || n == v.size()) {
        throw ConfigError("trajectory " + path + ":" + std::to_string(line_no) +
                          ": expected t_s and 8 lengths in mm");
      }
      if (!std::isfinite(x)) {
        throw ConfigError("trajectory " + path + ":" + std::to_string(line_no) + ": not finite");
      }
      v[n++] = x;
      p = end;
      while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
      if (*p == '\0') break;
      if (*p != ',') {
        throw ConfigError("trajectory " + path + ":" + std::to_string(line_no) +
                          ": fields must be separated by commas");
      }
      ++p;
    }
    if (n != v.size()) {
      throw ConfigError("trajectory " + path + ":" + std::to_string(line_no) +
                        ": expected 9 fields, got " + std::to_string(n));
    }
    if (!t_.empty() && v[0] <= t_.back()) {
      throw ConfigError("trajectory " + path + ":" + std::to_string(line_no) +
                        ": times must increase strictly");
    }
    for (std::size_t k = 1; k < v.size(); ++k) {
      if (!(v[k] >= 0.0 && v[k] <= range_mm)) {
        throw ConfigError("trajectory " + path + ":" + std::to_string(line_no) + ": L" +
                          std::to_string(k) + " = " + std::to_string(v[k]) +
                          " mm is outside the string range 0 .. " + std::to_string(range_mm) +
                          " mm");
      }
    }
    t_.push_back(v[0]);
    Lengths l{};
    std::copy(v.begin() + 1, v.end(), l.begin());
    len_.push_back(l);
  }
  if (t_.empty()) throw ConfigError("trajectory " + path + ": no rows");
}

std::size_t TrajectoryStimulus::interval(double t_s) const {
  if (t_s < t_.front()) return std::string::npos;
  if (t_s >= t_.back()) return t_.size() - 1;
  std::size_t i = hint_ < t_.size() - 1 ? hint_ : 0;
  if (t_[i] > t_s) i = 0;
  while (t_[i + 1] <= t_s) ++i;  // t_[i] <= t_s < t_[i + 1]
  hint_ = i;
  return i;
}

void TrajectoryStimulus::slope(std::size_t i, Lengths& out) const {
  out.fill(0.0);
  if (i == std::string::npos || i + 1 >= t_.size()) return;  // held before and after
  const double dt = t_[i + 1] - t_[i];
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = (len_[i + 1][k] - len_[i][k]) / dt;
}

void TrajectoryStimulus::lengthsAt(double t_s, Lengths& out_mm) const {
  const std::size_t i = interval(t_s);
  if (i == std::string::npos) {
    out_mm = len_.front();
    return;
  }
  if (i + 1 >= t_.size()) {
    out_mm = len_.back();
    return;
  }
  const double w = (t_s - t_[i]) / (t_[i + 1] - t_[i]);
  for (std::size_t k = 0; k < out_mm.size(); ++k) {
    out_mm[k] = len_[i][k] + w * (len_[i + 1][k] - len_[i][k]);
  }
}

void TrajectoryStimulus::ratesAt(double t_s, Lengths& out_mm_s) const {
  slope(interval(t_s), out_mm_s);
}

void TrajectoryStimulus::ratesBefore(double t_s, Lengths& out_mm_s) const {
  std::size_t i = interval(t_s);
  if (i != std::string::npos && t_s == t_[i]) i = i == 0 ? std::string::npos : i - 1;
  slope(i, out_mm_s);
}

double TrajectoryStimulus::nextBreak(double t_s) const {
  const auto it = std::upper_bound(t_.begin(), t_.end(), t_s);
  return it == t_.end() ? HUGE_VAL : *it;
}

StimulusLines::StimulusLines(std::shared_ptr<const Stimulus> stimulus,
                             const plant::StringEncoderConfig& encoder)
    : stimulus_(std::move(stimulus)), lines_([&] {
        std::array<plant::StringEncoderConfig, kChannels> e;
        e.fill(encoder);
        return e;
      }()) {
  Lengths l{}, v{};
  stimulus_->lengthsAt(0.0, l);
  stimulus_->ratesAt(0.0, v);
  lines_.start(l, v);
  lines_.setExtender([this](std::uint64_t cycle) { extend(cycle); });
}

void StimulusLines::extend(std::uint64_t cycle) {
  // Knots on the fixed grid and at the breaks, up to a little past what was asked.
  const std::uint64_t want = cycle + 8 * kKnotCycles;
  while (lines_.horizon() < want) {
    const std::uint64_t h = lines_.horizon();
    std::uint64_t next = (h / kKnotCycles + 1) * kKnotCycles;
    const double brk = stimulus_->nextBreak(static_cast<double>(h) / kSysclkHz);
    const bool at_break = brk * kSysclkHz < static_cast<double>(next);
    if (at_break) next = std::max(h + 1, static_cast<std::uint64_t>(std::ceil(brk * kSysclkHz)));
    const double t = static_cast<double>(next) / kSysclkHz;
    Lengths l{}, vin{}, vout{};
    stimulus_->lengthsAt(t, l);
    stimulus_->ratesBefore(at_break ? brk : t, vin);  // the slope up to the break
    stimulus_->ratesAt(t, vout);
    lines_.extendTo(next, l, vin, vout);
  }
}

}  // namespace petmoco::vboard
