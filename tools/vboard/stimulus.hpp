// SPDX-License-Identifier: MIT
// Encoder stimulus of the virtual board: eight string lengths as a function of simulated time
// (sines or a trajectory file), turned into quadrature lines for every sysclk cycle.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "petmoco/plant/string_encoder.hpp"

namespace petmoco::vboard {

inline constexpr double kSysclkHz = 49.152e6;
inline constexpr int kChannels = 8;

using Lengths = std::array<double, kChannels>;

/// String lengths (mm) of the eight channels at a simulated time (s, from the end of reset).
class Stimulus {
 public:
  virtual ~Stimulus() = default;
  virtual void lengthsAt(double t_s, Lengths& out_mm) const = 0;
};

/// L_k(t) = nominal + A_k sin(2 pi f_k t): every string starts at the nominal length (phase 0).
class SineStimulus final : public Stimulus {
 public:
  /// `amplitudes_mm` and `frequencies_hz` hold one value (used for every channel) or up to eight
  /// (missing channels repeat the last given value).
  /// @throws ConfigError if a list is empty or longer than 8, or a value is not finite.
  SineStimulus(const std::vector<double>& amplitudes_mm, const std::vector<double>& frequencies_hz,
               double nominal_mm);
  void lengthsAt(double t_s, Lengths& out_mm) const override;
  const Lengths& amplitudes() const { return amp_; }
  const Lengths& frequencies() const { return freq_; }
  double nominal() const { return nominal_; }

 private:
  Lengths amp_{}, freq_{};
  double nominal_;
};

/// A CSV trajectory: each line `t_s,L1,...,L8` (mm), times strictly increasing; blank lines and
/// lines starting with '#' are skipped, and a first line that does not start with a number is a
/// header. Lengths are interpolated linearly between rows and held before the first and after the
/// last row.
class TrajectoryStimulus final : public Stimulus {
 public:
  /// @throws ConfigError naming the file and line if it cannot be read or a row is malformed.
  explicit TrajectoryStimulus(const std::string& path);
  void lengthsAt(double t_s, Lengths& out_mm) const override;
  std::size_t rows() const { return t_.size(); }

 private:
  std::vector<double> t_;
  std::vector<Lengths> len_;
  mutable std::size_t hint_ = 0;  // the row of the last lookup (times mostly increase)
};

/// Drives the encoder lines cycle by cycle. The stimulus is evaluated exactly at the start and end
/// of every slice of kSliceCycles cycles and interpolated linearly in between, so the position
/// differs from the exact one by at most max|x''| (32 / 49.152 MHz)^2 / 8: for a sine of amplitude
/// A (counts) and frequency f, A (2 pi f)^2 5.3e-14 s^2 (2e-10 counts for 16 mm at 2 Hz, 5e-6
/// counts for 16 mm at 50 Hz), which moves an edge only when the exact position passes within that
/// distance of an integer in that cycle. Each channel's count is
/// floor((L - zero) * counts_per_mm) and its lines follow plant::levelsAt.
class LineDriver {
 public:
  static constexpr std::uint64_t kSliceCycles = 32;

  LineDriver(std::shared_ptr<const Stimulus> stimulus, const plant::StringEncoderConfig& encoder);

  /// Lines for cycle `n` (n cycles after the end of reset); calls with n, n+1, n+2, ... are cheap.
  void linesAt(std::uint64_t n, std::uint8_t& a, std::uint8_t& b, std::uint8_t& index) {
    if (n != next_ || n >= slice_end_) anchor(n);
    ++next_;
    a = b = index = 0;
    for (int k = 0; k < kChannels; ++k) {
      const auto c = static_cast<std::size_t>(k);
      const auto p = static_cast<std::int64_t>(std::floor(x_[c]));
      x_[c] += dx_[c];
      if (p != pos_[c]) {
        pos_[c] = p;
        const auto lv = plant::levelsAt(p, counts_per_rev_);
        lines_[c] = static_cast<std::uint8_t>((lv.a ? 1 : 0) | (lv.b ? 2 : 0) | (lv.index ? 4 : 0));
      }
      a = static_cast<std::uint8_t>(a | ((lines_[c] & 1) << k));
      b = static_cast<std::uint8_t>(b | (((lines_[c] >> 1) & 1) << k));
      index = static_cast<std::uint8_t>(index | (((lines_[c] >> 2) & 1) << k));
    }
  }

  /// The plant's integer position of every channel at cycle n (exact stimulus, no interpolation).
  std::array<std::int64_t, kChannels> positionsAt(std::uint64_t n) const;
  const Stimulus& stimulus() const { return *stimulus_; }

 private:
  void anchor(std::uint64_t n);

  std::shared_ptr<const Stimulus> stimulus_;
  plant::StringEncoder encoder_;
  std::int64_t counts_per_rev_;
  std::uint64_t next_ = ~0ull, slice_end_ = 0;
  Lengths end_len_{};  // the stimulus at end_cycle_, the end of the last slice
  std::uint64_t end_cycle_ = 0;
  bool have_end_ = false;
  std::array<double, kChannels> x_{}, dx_{};  // position (counts, real) and its step per cycle
  std::array<std::int64_t, kChannels> pos_{};
  std::array<std::uint8_t, kChannels> lines_{};
};

}  // namespace petmoco::vboard
