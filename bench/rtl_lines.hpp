// SPDX-License-Identifier: MIT
// Encoder-line stimuli of the RTL speed benchmarks (bench/enc, bench/core), precomputed so that a
// benchmark times only the simulation: all eight strings moving fast (every cycle has work), and
// head-like motion as stretches of constant lines (what quiet-cycle skipping is for).
#pragma once

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "petmoco/plant/lines.hpp"
#include "petmoco/plant/string_encoder.hpp"
#include "petmoco/plant/string_lines.hpp"
#include "petmoco/proto/registers.hpp"

namespace petmoco::bench {

using proto::kSysclkHz;
inline constexpr int kChannels = plant::kNumChannels;
inline constexpr std::size_t kStimulusCycles = 1 << 20;

/// One cycle of the eight lines.
struct Lines {
  std::uint8_t a, b, i;
};

/// All eight strings moving: 2 Hz sines of 2..16 mm, the fastest ~200 mm/s, sped up 16x so that
/// 2^20 cycles hold plenty of edges (every channel moves on every stretch of the buffer).
inline const std::vector<Lines>& stimulus() {
  static const std::vector<Lines> lines = [] {
    std::vector<Lines> v(kStimulusCycles);
    const plant::StringEncoder enc;
    for (std::size_t n = 0; n < kStimulusCycles; ++n) {
      Lines l{0, 0, 0};
      for (int k = 0; k < kChannels; ++k) {
        const double t = 16.0 * static_cast<double>(n) / kSysclkHz;
        const double len = 120.0 + 2.0 * (k + 1) * std::sin(2.0 * M_PI * 2.0 * t + k);
        const auto lv = enc.levelsFor(len);
        l.a = static_cast<std::uint8_t>(l.a | (lv.a << k));
        l.b = static_cast<std::uint8_t>(l.b | (lv.b << k));
        l.i = static_cast<std::uint8_t>(l.i | (lv.index << k));
      }
      v[n] = l;
    }
    return v;
  }();
  return lines;
}

/// A stretch of constant lines: the cycle at which it starts and its lines.
struct Stretch {
  std::uint64_t start;
  plant::Lines lines;
};

/// Seconds of board time that headMotion() covers.
inline constexpr double kHeadSeconds = 4.0;

/// Head-like motion of the eight strings (slow sines: 1.5..12 mm at 0.1..0.38 Hz, peak rates
/// 1..29 mm/s, as a head drifts and turns during a scan) through plant::StringLines (the plant
/// vboard and the co-simulation use), as stretches of constant lines over kHeadSeconds; the last
/// entry marks the end.
inline const std::vector<Stretch>& headMotion() {
  static const std::vector<Stretch> stretches = [] {
    std::array<plant::StringEncoderConfig, plant::kNumChannels> enc{};
    plant::StringLines src(enc, kSysclkHz);
    auto at = [](double t, plant::ChannelValues& len, plant::ChannelValues& v) {
      for (int k = 0; k < kChannels; ++k) {
        const double a = 1.5 * (k + 1), w = 2.0 * M_PI * (0.1 + 0.04 * k);
        const auto i = static_cast<std::size_t>(k);
        len[i] = 300.0 + a * std::sin(w * t + k);
        v[i] = a * w * std::cos(w * t + k);
      }
    };
    plant::ChannelValues len{}, v{};
    at(0.0, len, v);
    src.start(len, v);
    const auto knot = static_cast<std::uint64_t>(kSysclkHz / 1000.0);  // a knot every 1 ms
    const auto end = static_cast<std::uint64_t>(kHeadSeconds * kSysclkHz);
    for (std::uint64_t c = knot; c <= end + knot; c += knot) {
      at(static_cast<double>(c) / kSysclkHz, len, v);
      src.extendTo(c, len, v);
    }
    std::vector<Stretch> out;
    for (std::uint64_t c = 0; c < end; c = src.holdUntil(c)) out.push_back({c, src.linesAt(c)});
    out.push_back({end, src.linesAt(end)});
    return out;
  }();
  return stretches;
}

/// Simulated cycles per second (of CPU time) and the same as a multiple of real time.
inline void report(benchmark::State& state, std::uint64_t cycles) {
  state.counters["cycles_per_s"] =
      benchmark::Counter(static_cast<double>(cycles), benchmark::Counter::kIsRate);
  state.counters["x_real_time"] =
      benchmark::Counter(static_cast<double>(cycles) / kSysclkHz, benchmark::Counter::kIsRate);
}

}  // namespace petmoco::bench
