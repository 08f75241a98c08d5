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
                           const std::vector<double>& frequencies_hz, double nominal_mm)
    : amp_(spread(amplitudes_mm, "amplitude list")),
      freq_(spread(frequencies_hz, "frequency list")),
      nominal_(nominal_mm) {
  if (!std::isfinite(nominal_mm)) throw ConfigError("stimulus: nominal length is not finite");
}

void SineStimulus::lengthsAt(double t_s, Lengths& out_mm) const {
  for (std::size_t k = 0; k < out_mm.size(); ++k) {
    out_mm[k] = nominal_ + amp_[k] * std::sin(2.0 * M_PI * freq_[k] * t_s);
  }
}

TrajectoryStimulus::TrajectoryStimulus(const std::string& path) {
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
    t_.push_back(v[0]);
    Lengths l{};
    std::copy(v.begin() + 1, v.end(), l.begin());
    len_.push_back(l);
  }
  if (t_.empty()) throw ConfigError("trajectory " + path + ": no rows");
}

void TrajectoryStimulus::lengthsAt(double t_s, Lengths& out_mm) const {
  if (t_s <= t_.front()) {
    out_mm = len_.front();
    return;
  }
  if (t_s >= t_.back()) {
    out_mm = len_.back();
    return;
  }
  std::size_t i = hint_ < t_.size() - 1 ? hint_ : 0;
  if (t_[i] > t_s) i = 0;
  while (t_[i + 1] <= t_s) ++i;  // t_[i] <= t_s < t_[i + 1]
  hint_ = i;
  const double w = (t_s - t_[i]) / (t_[i + 1] - t_[i]);
  for (std::size_t k = 0; k < out_mm.size(); ++k) {
    out_mm[k] = len_[i][k] + w * (len_[i + 1][k] - len_[i][k]);
  }
}

LineDriver::LineDriver(std::shared_ptr<const Stimulus> stimulus,
                       const plant::StringEncoderConfig& encoder)
    : stimulus_(std::move(stimulus)), encoder_(encoder), counts_per_rev_(encoder_.countsPerRev()) {
  pos_.fill(std::numeric_limits<std::int64_t>::min());
}

void LineDriver::anchor(std::uint64_t n) {
  Lengths l0{}, l1{};
  if (have_end_ && n == end_cycle_) {
    l0 = end_len_;  // contiguous slices: the end of the last one is the start of this one
  } else {
    stimulus_->lengthsAt(static_cast<double>(n) / kSysclkHz, l0);
  }
  stimulus_->lengthsAt(static_cast<double>(n + kSliceCycles) / kSysclkHz, l1);
  end_len_ = l1;
  end_cycle_ = n + kSliceCycles;
  have_end_ = true;
  const auto& cfg = encoder_.config();
  for (std::size_t k = 0; k < x_.size(); ++k) {
    const double x0 = (l0[k] - cfg.zero_length_mm) * cfg.counts_per_mm;
    const double x1 = (l1[k] - cfg.zero_length_mm) * cfg.counts_per_mm;
    x_[k] = x0;
    dx_[k] = (x1 - x0) / static_cast<double>(kSliceCycles);
  }
  next_ = n;
  slice_end_ = n + kSliceCycles;
}

std::array<std::int64_t, kChannels> LineDriver::positionsAt(std::uint64_t n) const {
  Lengths l{};
  stimulus_->lengthsAt(static_cast<double>(n) / kSysclkHz, l);
  std::array<std::int64_t, kChannels> out{};
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = encoder_.positionFor(l[k]);
  return out;
}

}  // namespace petmoco::vboard
