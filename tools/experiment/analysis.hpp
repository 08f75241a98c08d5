// SPDX-License-Identifier: MIT
// The measurements the experiments make on their logs: statistics, interpolation, latency by
// least-squares time shift, lag by sliding-window cross-correlation.
#pragma once

#include <cstddef>
#include <vector>

namespace petmoco::experiment {

/// Mean and population standard deviation (numpy's mean/std, ddof = 0).
struct MeanSd {
  double mean = 0.0;
  double sd = 0.0;
  std::size_t n = 0;
};
MeanSd meanSd(const std::vector<double>& x);
double maxOf(const std::vector<double>& x);
/// The q-quantile (0..1) by linear interpolation between order statistics.
double quantile(std::vector<double> x, double q);

/// A sampled signal with its derivative (NaN-free, times increasing).
struct Signal {
  std::vector<double> t, x, dx;
  /// Value at time t: cubic Hermite between samples when dx is filled, else linear; held outside.
  double at(double time) const;
  double rateAt(double time) const;  ///< derivative (linear interpolation of dx, or slope of x)
  bool covers(double time) const { return !t.empty() && time >= t.front() && time <= t.back(); }
};

/// The time shift tau (s) in [lo, hi] that best aligns `measured` with `reference`:
/// minimises sum_i (measured.x_i - reference(t_i - tau))^2 over the samples whose shifted times
/// fall inside the reference (a 0.1 ms grid, then parabolic refinement). A positive tau means the
/// measurement lags the reference.
struct ShiftFit {
  double tau_s = 0.0;
  MeanSd abs_error;  ///< |measured - reference(t - tau)| after the shift
  std::size_t n = 0;
};
ShiftFit fitShift(const std::vector<double>& t, const std::vector<double>& measured,
                  const Signal& reference, double lo_s, double hi_s);
/// The residuals |measured - reference(t - tau)| at a given shift.
MeanSd residual(const std::vector<double>& t, const std::vector<double>& measured,
                const Signal& reference, double tau_s, bool use_rate = false);

/// Lag of `follower` behind `leader` (both sampled at the same uniform times, period dt) by
/// normalized cross-correlation over sliding windows: for every window (length window_s, step
/// step_s) whose leader moves (SD > min_sd), the lag in [0, max_lag_s] that maximizes the
/// correlation, refined by a parabola through the peak.
std::vector<double> slidingLags(const std::vector<double>& leader,
                                const std::vector<double>& follower, double dt, double window_s,
                                double step_s, double max_lag_s, double min_sd);

/// First derivative by Savitzky-Golay (window, order) of samples at rate_hz (scipy's 'interp').
std::vector<double> savgolDerivative(const std::vector<double>& x, double rate_hz, int window = 17,
                                     int order = 4);

}  // namespace petmoco::experiment
