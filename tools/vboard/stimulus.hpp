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

#include "petmoco/plant/lines.hpp"
#include "petmoco/plant/string_encoder.hpp"
#include "petmoco/plant/string_lines.hpp"
#include "petmoco/proto/registers.hpp"

namespace petmoco::vboard {

using proto::kSysclkHz;
inline constexpr int kChannels = 8;

using Lengths = std::array<double, kChannels>;

/// Longest string a stimulus may ask for (mm): the 200 mm working range of the string encoders of
/// the proposed geometry (docs/kinematics.md). A length outside 0..range is refused at load.
inline constexpr double kDefaultStringRangeMm = 200.0;

/// String lengths (mm) of the eight channels at a simulated time (s, from the end of reset).
class Stimulus {
 public:
  virtual ~Stimulus() = default;
  virtual void lengthsAt(double t_s, Lengths& out_mm) const = 0;
  /// Rates (mm/s) just after t_s.
  virtual void ratesAt(double t_s, Lengths& out_mm_s) const = 0;
  /// Rates just before t_s (differs from ratesAt only at a break).
  virtual void ratesBefore(double t_s, Lengths& out_mm_s) const { ratesAt(t_s, out_mm_s); }
  /// The first time after t_s at which the rates jump (infinity: never).
  virtual double nextBreak(double /*t_s*/) const { return HUGE_VAL; }
};

/// L_k(t) = nominal + A_k sin(2 pi f_k t): every string starts at the nominal length (phase 0).
class SineStimulus final : public Stimulus {
 public:
  /// `amplitudes_mm` and `frequencies_hz` hold one value (used for every channel) or up to eight
  /// (missing channels repeat the last given value).
  /// @throws ConfigError if a list is empty or longer than 8, a value is not finite, or a string
  /// would leave 0..range_mm.
  SineStimulus(const std::vector<double>& amplitudes_mm, const std::vector<double>& frequencies_hz,
               double nominal_mm, double range_mm = kDefaultStringRangeMm);
  void lengthsAt(double t_s, Lengths& out_mm) const override;
  void ratesAt(double t_s, Lengths& out_mm_s) const override;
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
/// last row (the rates jump at every row: each row time is a break).
class TrajectoryStimulus final : public Stimulus {
 public:
  /// @throws ConfigError naming the file and line if it cannot be read, a row is malformed, or a
  /// length is outside the string range 0..range_mm.
  explicit TrajectoryStimulus(const std::string& path, double range_mm = kDefaultStringRangeMm);
  void lengthsAt(double t_s, Lengths& out_mm) const override;
  void ratesAt(double t_s, Lengths& out_mm_s) const override;
  void ratesBefore(double t_s, Lengths& out_mm_s) const override;
  double nextBreak(double t_s) const override;
  std::size_t rows() const { return t_.size(); }

 private:
  /// The row interval [t_[i], t_[i+1]) holding t_s (t_.size() - 1 past the end, npos before).
  std::size_t interval(double t_s) const;
  void slope(std::size_t i, Lengths& out) const;

  std::vector<double> t_;
  std::vector<Lengths> len_;
  mutable std::size_t hint_ = 0;  // the row of the last lookup (times mostly increase)
};

/// The stimulus as encoder lines (plant::StringLines): knots every kKnotCycles cycles (and at
/// every rate break of the stimulus) with the stimulus's exact lengths and rates, cubic Hermite in
/// between, edges solved in advance so the board stepper can jump from edge to edge. For a sine of
/// amplitude A (counts) and frequency f the curve is within A (2 pi f h)^4 / 384 of the sine
/// (h = 83 us: 1.2e-7 counts for 16 mm at 50 Hz), so an edge moves only when the exact position
/// passes that close to an integer. Each channel's count is floor((L - zero) * counts_per_mm) and
/// its lines follow plant::levelsAt.
class StimulusLines final : public plant::LineSource {
 public:
  static constexpr std::uint64_t kKnotCycles = 4096;

  StimulusLines(std::shared_ptr<const Stimulus> stimulus,
                const plant::StringEncoderConfig& encoder);

  plant::Lines linesAt(std::uint64_t cycle) override { return lines_.linesAt(cycle); }
  std::uint64_t holdUntil(std::uint64_t cycle) override { return lines_.holdUntil(cycle); }
  /// Position of a channel (1..8) at the last query.
  std::int64_t position(int channel) const { return lines_.position(channel); }
  const Stimulus& stimulus() const { return *stimulus_; }
  const plant::StringLines& strings() const { return lines_; }

 private:
  void extend(std::uint64_t cycle);

  std::shared_ptr<const Stimulus> stimulus_;
  plant::StringLines lines_;
};

}  // namespace petmoco::vboard
