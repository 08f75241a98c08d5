// SPDX-License-Identifier: MIT
// EdgeTimingKalman against encoder samples generated in the test from known motions: edges where
// the position crosses an integer, edge times quantised to the 49.152 MHz tick and delayed by the
// firmware's filter, register durations as docs/registers.md defines them, read every 1 ms.
#include "petmoco/filter/edge_timing_kalman.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "petmoco/filter/moving_average.hpp"

namespace {

using petmoco::filter::EdgeSample;
using petmoco::filter::EdgeTiming;
using petmoco::filter::EdgeTimingKalman;

constexpr double kTick = 1.0 / 49.152e6;
constexpr double kPi = 3.14159265358979323846;
constexpr double kFilterDelayTicks = 12.0;  // debounce 9 + 3 (docs/registers.md)

struct Edge {
  double tick;  // quantised event tick (after the filter delay)
  bool up;
};

// A test-side encoder: edges of x(t) (counts) found on a 2 us grid and refined by bisection.
class TestEncoder {
 public:
  TestEncoder(std::function<double(double)> x, double duration_s) : x_(std::move(x)) {
    const double h = 2e-6;
    double prev = x_(0.0);
    count_ = static_cast<std::int64_t>(std::floor(prev));
    for (double t = h; t <= duration_s; t += h) {
      const double now = x_(t);
      // Crossings of the integers between prev and now (at most a few per step).
      while (std::floor(now) > static_cast<double>(count_)) {
        const double level = static_cast<double>(count_ + 1);
        addEdge(refine(t - h, t, level), true);
        ++count_;
      }
      while (now < static_cast<double>(count_)) {
        const double level = static_cast<double>(count_);
        addEdge(refine(t - h, t, level), false);
        --count_;
      }
      prev = now;
    }
    count_ = static_cast<std::int64_t>(std::floor(x_(0.0)));
  }

  // The sample read at time t: count, the registers' durations, and velocity and acceleration as
  // the stock dVRK host decodes PERIOD, QTR1 and QTR5 (each quarter holds its ticks - 1).
  EdgeSample read(double t) const {
    EdgeSample out;
    EdgeTiming& s = out.timing;
    const double tick_now = std::floor(t / kTick);
    // Events up to now.
    std::size_t n = 0;
    while (n < edges_.size() && edges_[n].tick <= tick_now) ++n;
    std::int64_t count = static_cast<std::int64_t>(std::floor(x_(0.0)));
    for (std::size_t i = 0; i < n; ++i) count += edges_[i].up ? 1 : -1;
    out.count = static_cast<std::int32_t>(count);
    s.tick_s = kTick;
    if (n < 6) return out;  // the test sample starts once five quarters exist
    const Edge& e0 = edges_[n - 1];
    s.timing = true;
    const double cycle_ticks = e0.tick - edges_[n - 5].tick;
    const double q1_ticks = e0.tick - edges_[n - 2].tick;
    const double q5_ticks = edges_[n - 5].tick - edges_[n - 6].tick;
    s.cycle_s = cycle_ticks * kTick;
    s.qtr1_s = q1_ticks * kTick;
    s.qtr5_s = q5_ticks * kTick;
    s.since_edge_s = (tick_now - e0.tick + kFilterDelayTicks + 0.5) * kTick;
    s.positive = e0.up;
    s.last_edge_up = e0.up;
    bool same = true;
    for (std::size_t k = n - 5; k < n; ++k) same = same && edges_[k].up == e0.up;
    s.cycle_valid = same;
    s.acceleration_valid = same && edges_[n - 6].up == e0.up;
    s.at_rest = s.since_edge_s > 1.365;
    const double sign = e0.up ? 1.0 : -1.0;
    const double p = cycle_ticks - 4.0, q1 = q1_ticks - 1.0, q5 = q5_ticks - 1.0;
    const double p_prev = p - q1 + q5;
    if (s.cycle_valid && p > 0) out.velocity_cps = sign * 4.0 / (p * kTick);
    if (s.acceleration_valid && p > 0 && p_prev > 0 && q1 > 0 && q5 > 0) {
      out.acceleration_cps2 = sign * 8.0 * (q5 - q1) / (p * p_prev * kTick * kTick * (q1 + q5));
    }
    return out;
  }

 private:
  double refine(double a, double b, double level) const {
    const double fa = x_(a) - level;
    for (int i = 0; i < 40; ++i) {
      const double m = 0.5 * (a + b);
      if ((x_(m) - level) * fa > 0) {
        a = m;
      } else {
        b = m;
      }
    }
    return 0.5 * (a + b);
  }
  void addEdge(double t, bool up) {
    edges_.push_back(Edge{std::ceil(t / kTick) + kFilterDelayTicks, up});
  }
  std::function<double(double)> x_;
  std::vector<Edge> edges_;
  std::int64_t count_ = 0;
};

struct Stats {
  double rms_velocity = 0, max_velocity = 0, rms_position = 0, max_position = 0;
};

// Runs the filter over [0, T] at 1 kHz and compares with the truth after `skip_s`.
Stats run(const std::function<double(double)>& x, const std::function<double(double)>& v,
          double duration_s, double skip_s, EdgeTimingKalman& kf) {
  TestEncoder enc(x, duration_s + 0.01);
  Stats st;
  int n = 0;
  for (double t = 0.001; t <= duration_s; t += 0.001) {
    const auto& e = kf.update(enc.read(t), t);
    if (t < skip_s) continue;
    const double ev = e.velocity - v(t);
    const double ep = e.position - x(t);
    st.rms_velocity += ev * ev;
    st.rms_position += ep * ep;
    st.max_velocity = std::max(st.max_velocity, std::fabs(ev));
    st.max_position = std::max(st.max_position, std::fabs(ep));
    ++n;
  }
  st.rms_velocity = std::sqrt(st.rms_velocity / n);
  st.rms_position = std::sqrt(st.rms_position / n);
  return st;
}

TEST(EdgeTimingKalman, TracksAConstantSpeedExactly) {
  EdgeTimingKalman kf;
  const double v0 = 3000.0;  // counts/s = 50 mm/s
  const Stats st =
      run([&](double t) { return 100.3 + v0 * t; }, [&](double) { return v0; }, 1.0, 0.1, kf);
  EXPECT_LT(st.rms_velocity, 1.0);  // counts/s (0.017 mm/s)
  EXPECT_LT(st.max_position, 0.1);  // counts
}

// The 2 Hz sine of the paper's encoder test: 10 mm at 60 counts/mm.
TEST(EdgeTimingKalman, FollowsThePapersSineWithoutLag) {
  const double A = 600.0, w = 2 * kPi * 2.0;
  auto x = [&](double t) { return 1000.0 + A * std::sin(w * t); };
  auto v = [&](double t) { return A * w * std::cos(w * t); };
  EdgeTimingKalman kf;
  const Stats st = run(x, v, 2.0, 0.2, kf);
  RecordProperty("velocity_rms_cps", std::to_string(st.rms_velocity));
  RecordProperty("velocity_max_cps", std::to_string(st.max_velocity));
  RecordProperty("position_rms_counts", std::to_string(st.rms_position));
  RecordProperty("position_max_counts", std::to_string(st.max_position));
  // Peak speed 7540 counts/s (126 mm/s), acceleration 9.5e4 counts/s^2. With ideal edges the
  // only noise is the tick quantisation (measured: 0.32 / 1.3 counts/s, 0.0004 / 0.005 counts).
  EXPECT_LT(st.rms_velocity, 3.0);   // 0.05 mm/s
  EXPECT_LT(st.max_velocity, 15.0);  // 0.25 mm/s, at the turnarounds
  EXPECT_LT(st.rms_position, 0.01);
  EXPECT_LT(st.max_position, 0.05);

  // The paper's method on the same samples, for scale: the firmware's 4/(P T) averaged over 30.
  TestEncoder enc(x, 2.01);
  petmoco::filter::MovingAverage ma(30);
  double rms = 0;
  int n = 0;
  for (double t = 0.001; t <= 2.0; t += 0.001) {
    const EdgeSample s = enc.read(t);
    const double raw = s.velocity_cps;
    const double m = ma.push(raw);
    if (t < 0.2) continue;
    rms += (m - v(t)) * (m - v(t));
    ++n;
  }
  rms = std::sqrt(rms / n);
  RecordProperty("moving_average_velocity_rms_cps", std::to_string(rms));
  EXPECT_GT(rms, 100.0 * st.rms_velocity);  // the 14.5 ms delay of the average dominates
}

TEST(EdgeTimingKalman, StopsAtRestAndStartsAgain) {
  // Ramp up, hold still for 0.3 s, ramp back.
  auto x = [](double t) {
    if (t < 0.2) return 50.0 + 0.5 * 20000.0 * t * t;  // accelerate at 20000 counts/s^2
    if (t < 0.4) return 450.0 + 4000.0 * (t - 0.2) - 0.5 * 20000.0 * (t - 0.2) * (t - 0.2);
    if (t < 0.7) return 850.0 + 0.25;
    return 850.25 - 0.5 * 20000.0 * (t - 0.7) * (t - 0.7);
  };
  auto v = [](double t) {
    if (t < 0.2) return 20000.0 * t;
    if (t < 0.4) return 4000.0 - 20000.0 * (t - 0.2);
    if (t < 0.7) return 0.0;
    return -20000.0 * (t - 0.7);
  };
  EdgeTimingKalman kf;
  TestEncoder enc(x, 0.9);
  double worst_rest = 0, worst_move = 0;
  for (double t = 0.001; t <= 0.85; t += 0.001) {
    const auto& e = kf.update(enc.read(t), t);
    if (t > 0.45 && t < 0.7) worst_rest = std::max(worst_rest, std::fabs(e.velocity));
    if (t > 0.75) worst_move = std::max(worst_move, std::fabs(e.velocity - v(t)));
    if (t > 0.45 && t < 0.7) {
      EXPECT_GE(e.position, 850.0 - 0.05);
      EXPECT_LE(e.position, 851.0 + 0.05);
    }
  }
  EXPECT_LT(worst_rest, 25.0);   // counts/s: the bound 1 / RUN T is 20 counts/s 0.05 s after
  EXPECT_LT(worst_move, 400.0);  // restart from rest: the first edges take a few ms
  EXPECT_GT(kf.boundUpdates(), 0u);
}

TEST(EdgeTimingKalman, OutputsStayFiniteAndBoundedOnGarbage) {
  EdgeTimingKalman kf;
  EdgeSample sample;
  EdgeTiming& s = sample.timing;
  s.timing = true;
  s.tick_s = kTick;
  s.cycle_valid = true;
  s.acceleration_valid = true;
  for (int i = 0; i < 200; ++i) {
    sample.count = (i * 7919) % 101 - 50;
    sample.velocity_cps = i % 5 == 0 ? std::nan("") : (i % 2 == 0 ? 1.0 : -1.0) * 4.0e4 * (i % 9);
    sample.acceleration_cps2 = i % 6 == 0 ? 1e300 : -3e5 * (i % 4);
    s.cycle_s = i % 3 == 0 ? 1e-9 : 1e-3 * (i % 5);
    s.qtr1_s = i % 4 == 0 ? std::nan("") : 2e-4;
    s.qtr5_s = 3e-4;
    s.since_edge_s = i % 7 == 0 ? -1.0 : 1e-4 * (i % 11);
    s.positive = i % 2 == 0;
    const auto& e = kf.update(sample, 0.001 * i);
    ASSERT_TRUE(std::isfinite(e.position) && std::isfinite(e.velocity) &&
                std::isfinite(e.acceleration));
    EXPECT_LE(std::fabs(e.velocity), 60000.0);
    EXPECT_NEAR(e.position, sample.count + 0.5, 1.5 + 1e-9);
  }
}

}  // namespace
