// SPDX-License-Identifier: MIT
// Randomized per-cycle stimulus for one encoder channel: motion profiles turned into quadrature
// levels, plus the ugly cases (glitches, simultaneous A/B changes, stray index pulses of every
// width, preloads at any time, INDEX_STATUS writes, resets). Deterministic for a seed.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "petmoco/plant/string_encoder.hpp"
#include "petmoco/proto/registers.hpp"

namespace petmoco::test {

/// What one channel sees in one cycle.
struct ChannelCycle {
  bool rst = false;
  bool a = false, b = false, index = false;
  bool load = false;
  std::uint32_t load_value = 0;
  bool ctrl_we = false;
  std::uint32_t ctrl_wdata = 0;
};

/// Rates of the rare events, per cycle.
struct StimulusRates {
  double glitch = 5e-5;       ///< a pulse on A, B or I of 1..2N+2 cycles
  double jump = 5e-6;         ///< position jumps by 2 counts: A and B change together
  double stray_index = 5e-6;  ///< an index pulse not tied to the position, of 1..60 cycles
  double load = 4e-6;         ///< ENC_LOAD write (random or near the 24-bit wrap)
  double ctrl = 4e-6;         ///< INDEX_STATUS write (arm homing and/or clear)
  double reset = 2e-7;        ///< synchronous reset
};

class ChannelStimulus {
 public:
  static constexpr double kSysclkHz = proto::kSysclkHz;
  static constexpr double kCountsPerMm = 60.0;

  ChannelStimulus(std::uint64_t seed, int debounce_len, const StimulusRates& rates = {})
      : rng_(seed), debounce_len_(debounce_len), rates_(rates) {
    counts_per_rev_ = uniformInt(40, 3000);
    position_ = uniformReal(-5000.0, 5000.0);
    newSegment();
  }

  /// The stimulus of the next cycle.
  ChannelCycle next() {
    ChannelCycle cycle;
    advanceMotion();
    auto levels =
        plant::levelsAt(static_cast<std::int64_t>(std::floor(position_ + jumps_)), counts_per_rev_);
    cycle.a = levels.a;
    cycle.b = levels.b;
    cycle.index = levels.index;

    if (chance(rates_.jump)) jumps_ += chance(0.5) ? 2.0 : -2.0;  // persists in every motion
    if (glitch_left_ == 0 && chance(rates_.glitch)) {
      glitch_line_ = uniformInt(0, 2);
      glitch_left_ = uniformInt(1, 2 * debounce_len_ + 2);
    }
    if (glitch_left_ > 0) {
      --glitch_left_;
      if (glitch_line_ == 0) cycle.a = !cycle.a;
      if (glitch_line_ == 1) cycle.b = !cycle.b;
      if (glitch_line_ == 2) cycle.index = !cycle.index;
    }
    if (stray_left_ == 0 && chance(rates_.stray_index)) stray_left_ = uniformInt(1, 60);
    if (stray_left_ > 0) {
      --stray_left_;
      cycle.index = true;
    }
    if (chance(rates_.load)) {
      cycle.load = true;
      switch (uniformInt(0, 3)) {
        case 0:
          cycle.load_value = 0xFFFFFFu - static_cast<std::uint32_t>(uniformInt(0, 15));
          break;
        case 1:
          cycle.load_value = static_cast<std::uint32_t>(uniformInt(0, 15));
          break;
        case 2:
          cycle.load_value = 0x800000u;
          break;
        default:
          cycle.load_value = static_cast<std::uint32_t>(rng_());
          break;  // bits above 23 ignored
      }
    }
    if (chance(rates_.ctrl)) {
      cycle.ctrl_we = true;
      cycle.ctrl_wdata = static_cast<std::uint32_t>(rng_());
    }
    cycle.rst = chance(rates_.reset);
    return cycle;
  }

  /// Force the next `cycles` cycles to be a dwell (for long saturation runs).
  void dwell(std::int64_t cycles) {
    kind_ = Kind::kDwell;
    segment_left_ = cycles;
  }

 private:
  enum class Kind { kDwell, kConstant, kFast, kHeadSine, kDither, kCreep, kOverspeed };

  void newSegment() {
    const int pick = uniformInt(0, 99);
    t_ = 0.0;
    centre_ = position_;
    if (pick < 10) {
      kind_ = Kind::kDwell;
      segment_left_ = uniformInt(500, 50000);
    } else if (pick < 30) {
      // Faster than the strings ever move, but within what the counter must follow: one count
      // every 12..2000 cycles (0.4 to 68 m/s at 60 counts/mm).
      kind_ = Kind::kFast;
      velocity_ = (chance(0.5) ? 1.0 : -1.0) /
                  std::pow(10.0, uniformReal(std::log10(12.0), std::log10(2000.0)));
      segment_left_ = uniformInt(2000, 100000);
    } else if (pick < 45) {
      // Constant speed, log-uniform from 0.01 mm/s to 500 mm/s, either direction.
      kind_ = Kind::kConstant;
      const double mm_s = std::pow(10.0, uniformReal(-2.0, std::log10(500.0)));
      velocity_ = (chance(0.5) ? 1.0 : -1.0) * mm_s * kCountsPerMm / kSysclkHz;  // counts/cycle
      segment_left_ = uniformInt(20000, 200000);
    } else if (pick < 65) {
      // 2 Hz head-like motion, 5..20 mm amplitude, random phase (so reversals come up).
      kind_ = Kind::kHeadSine;
      amplitude_ = uniformReal(5.0, 20.0) * kCountsPerMm;
      omega_ = 2.0 * M_PI * 2.0 / kSysclkHz;
      phase_ = uniformReal(0.0, 2.0 * M_PI);
      centre_ = position_ - amplitude_ * std::sin(phase_);
      segment_left_ = uniformInt(100000, 400000);
    } else if (pick < 80) {
      // Reversals around an edge: small fast oscillation (0.3..4 counts at 20..3000 Hz).
      kind_ = Kind::kDither;
      amplitude_ = uniformReal(0.3, 4.0);
      omega_ = 2.0 * M_PI * std::pow(10.0, uniformReal(std::log10(20.0), std::log10(3000.0))) /
               kSysclkHz;
      phase_ = 0.0;
      centre_ = std::floor(position_) + uniformReal(-0.2, 0.2);
      segment_left_ = uniformInt(20000, 200000);
    } else if (pick < 95) {
      // Creep near zero speed with position noise that chatters across an edge.
      kind_ = Kind::kCreep;
      velocity_ = uniformReal(-20.0, 20.0) / kSysclkHz;  // up to 20 counts/s
      noise_ = uniformReal(0.0, 0.05);
      segment_left_ = uniformInt(20000, 200000);
    } else {
      // Faster than the debounce can follow: edges every 4..40 cycles.
      kind_ = Kind::kOverspeed;
      velocity_ = (chance(0.5) ? 1.0 : -1.0) / uniformReal(4.0, 40.0);
      segment_left_ = uniformInt(200, 5000);
    }
  }

  void advanceMotion() {
    if (segment_left_-- <= 0) newSegment();
    t_ += 1.0;
    switch (kind_) {
      case Kind::kDwell:
        break;
      case Kind::kConstant:
      case Kind::kFast:
      case Kind::kOverspeed:
        position_ += velocity_;
        break;
      case Kind::kHeadSine:
      case Kind::kDither:
        position_ = centre_ + amplitude_ * std::sin(omega_ * t_ + phase_);
        break;
      case Kind::kCreep:
        centre_ += velocity_;
        position_ = centre_ + (noise_ > 0.0 ? uniformReal(-noise_, noise_) : 0.0);
        break;
    }
  }

  bool chance(double p) { return unit_(rng_) < p; }
  int uniformInt(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  double uniformReal(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }

  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  int debounce_len_;
  StimulusRates rates_;
  std::int64_t counts_per_rev_ = 3000;
  Kind kind_ = Kind::kDwell;
  std::int64_t segment_left_ = 0;
  double position_ = 0.0, centre_ = 0.0, velocity_ = 0.0, amplitude_ = 0.0, omega_ = 0.0;
  double phase_ = 0.0, noise_ = 0.0, t_ = 0.0;
  double jumps_ = 0.0;  ///< accumulated 2-count jumps, added to the motion's position
  int glitch_line_ = 0, glitch_left_ = 0, stray_left_ = 0;
};

}  // namespace petmoco::test
