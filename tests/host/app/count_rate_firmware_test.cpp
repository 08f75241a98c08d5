// SPDX-License-Identifier: MIT
// The count-versus-velocity check on what the firmware really reports: the reference model of an
// encoder channel (sim/model, cycle by cycle at 49.152 MHz) follows string motions of the kind
// petmoco-vboard plays and the loops see (slow and fast sines, turning points, a ramp from rest);
// its counts and edge-timing velocity, read at 1 kHz and decoded as the host does, must never
// trip the check. Counts that stop while the edges go on must.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "petmoco/board/encoder_velocity.hpp"
#include "petmoco/control/plausibility.hpp"
#include "petmoco/model/enc_channel.hpp"
#include "petmoco/plant/string_encoder.hpp"

namespace petmoco::app {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kCyclesPerMs = 49152;

/// What one run of a string motion through the firmware model and the check gives.
struct RateRun {
  /// The smallest tolerance_counts (at the default tolerance_rel) that no window exceeds.
  double needed_counts = 0.0;
  /// The first fault with the default configuration.
  control::MeasurementFault fault;
};

/// Runs `seconds` of the string length `length_mm(t)` through one firmware channel, read at
/// 1 kHz and decoded as the host does (the channel's sample copied to all six strings), into two
/// checks: the default one, and one with tolerance_counts 0 whose every mismatch shows how many
/// counts the window needed. With freeze_counts_after_half the counts stop half-way while the
/// edges go on.
RateRun runMotion(const std::function<double(double)>& length_mm, double seconds,
                  bool freeze_counts_after_half = false) {
  model::EncChannel channel;
  const plant::StringEncoder encoder;
  control::CountRateMonitor monitor;
  control::CountRateConfig zero;
  zero.tolerance_counts = 0.0;
  control::CountRateMonitor measure(zero);
  RateRun run;
  std::int32_t frozen = 0;
  const int samples = static_cast<int>(seconds * 1000.0);
  for (int k = 0; k < samples; ++k) {
    for (int n = 0; n < kCyclesPerMs; ++n) {
      const double t = (k * kCyclesPerMs + n) / (1000.0 * kCyclesPerMs);
      const plant::QuadratureLevels lv = encoder.levelsFor(length_mm(t));
      channel.step({false, lv.a, lv.b, lv.index});
    }
    const board::EncoderVelocity v = board::decodeEncoderVelocity(channel.period(), channel.qtr1(),
                                                                  channel.qtr5(), channel.run());
    control::EncoderSample s;
    s.t_ns = static_cast<std::int64_t>(k + 1) * 1'000'000;
    s.board_time_s = (k + 1) * 1e-3;
    const std::int32_t count = static_cast<std::int32_t>(channel.encData() & 0xFFFFFFu) - 0x800000;
    if (!freeze_counts_after_half || k < samples / 2) frozen = count;
    for (int i = 0; i < 6; ++i) {
      s.counts[static_cast<std::size_t>(i)] = frozen;
      s.count_rates_cps[i] = v.velocity_cps;
      s.count_run_s[i] = v.run_s;
    }
    s.rates_valid = true;
    const control::MeasurementFault f = monitor.update(s);
    if (f.reason != control::SafetyReason::kNone &&
        run.fault.reason == control::SafetyReason::kNone) {
      run.fault = f;
    }
    const control::MeasurementFault m = measure.update(s);
    if (m.reason != control::SafetyReason::kNone) {
      run.needed_counts = std::max(run.needed_counts, m.value - m.limit);
    }
  }
  return run;
}

/// A sine of the string length with a turning point (its hardest part) at 0.1 s and every
/// 1/(2 f) after it.
std::function<double(double)> sine(double amplitude_mm, double frequency_hz) {
  return [=](double t) {
    return 120.0 + amplitude_mm * std::cos(2.0 * kPi * frequency_hz * (t - 0.1));
  };
}

TEST(CountRateOnTheFirmwareModel, SinesOfEverySpeedNeverTrip) {
  struct Motion {
    double amplitude_mm, frequency_hz;
  };
  const double tolerance = control::CountRateConfig{}.tolerance_counts;
  // Up to 20 mm at 4 Hz: 0.5 m/s and 12.6 m/s^2 at the turning points, beyond the paper's
  // fastest head; each run holds at least one turning point after a full window.
  double worst = 0.0;
  for (const Motion m : {Motion{0.2, 0.3}, Motion{1.0, 0.5}, Motion{4.0, 1.3}, Motion{12.0, 1.7},
                         Motion{20.0, 3.0}, Motion{20.0, 4.0}}) {
    const RateRun run = runMotion(sine(m.amplitude_mm, m.frequency_hz), 0.35);
    EXPECT_EQ(run.fault.reason, control::SafetyReason::kNone)
        << m.amplitude_mm << " mm at " << m.frequency_hz << " Hz: mismatch " << run.fault.value
        << " counts, limit " << run.fault.limit;
    EXPECT_LT(run.needed_counts, tolerance);
    worst = std::max(worst, run.needed_counts);
  }
  std::printf("count-rate check on the firmware model: sines need %.2f counts of the %.0f\n", worst,
              tolerance);
}

TEST(CountRateOnTheFirmwareModel, ARampFromRestAndAStopNeverTrip) {
  // Rest, then 5 m/s^2 up to 0.3 m/s, then a stop at 5 m/s^2 (a head's hardest move).
  const RateRun run = runMotion(
      [](double t) {
        const double t0 = 0.05, a = 5000.0, v = 300.0, tr = v / a;
        if (t < t0) return 120.0;
        const double u = t - t0;
        if (u < tr) return 120.0 + 0.5 * a * u * u;
        const double x1 = 0.5 * a * tr * tr;
        if (u < 0.15) return 120.0 + x1 + v * (u - tr);
        const double x2 = x1 + v * (0.15 - tr);
        const double w = std::min(u - 0.15, tr);
        return 120.0 + x2 + v * w - 0.5 * a * w * w;
      },
      0.35);
  EXPECT_EQ(run.fault.reason, control::SafetyReason::kNone)
      << "mismatch " << run.fault.value << " counts, limit " << run.fault.limit;
  EXPECT_LT(run.needed_counts, control::CountRateConfig{}.tolerance_counts);
}

TEST(CountRateOnTheFirmwareModel, CountsThatStopWhileTheEdgesGoOnTrip) {
  const RateRun run = runMotion([](double t) { return 120.0 + 50.0 * t; }, 0.2, true);
  EXPECT_EQ(run.fault.reason, control::SafetyReason::kCountRateMismatch);
  EXPECT_EQ(run.fault.string, 1);
}

}  // namespace
}  // namespace petmoco::app
