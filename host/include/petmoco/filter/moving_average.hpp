// SPDX-License-Identifier: MIT
// Causal moving average over a fixed window (the paper's 30 samples at 1 kHz).
#pragma once

#include <vector>

namespace petmoco::filter {

/// Causal moving average of the newest `window` samples, O(1) per sample.
///
/// Group delay: a length-N boxcar delays every frequency by (N-1)/2 samples (linear phase), so the
/// paper's N = 30 at 1 kHz lags by 14.5 ms, its "filter latency ~15 ms". Until N samples have
/// arrived, push() returns the mean of the samples so far.
///
/// The running sum is re-summed from the buffer once per N samples, so rounding does not drift;
/// the buffer is allocated in the constructor and push() never allocates, locks or throws.
class MovingAverage {
 public:
  /// @throws petmoco::ConfigError if window < 1.
  explicit MovingAverage(int window);

  /// Adds the newest sample and returns the mean of the newest min(count, window) samples.
  double push(double x) noexcept;
  /// The value returned by the last push() (0 before the first).
  double value() const noexcept { return value_; }
  /// True once `window` samples have arrived.
  bool ready() const noexcept { return count_ >= window_; }
  /// Forgets all samples.
  void reset() noexcept;

  int window() const noexcept { return window_; }
  /// Group delay in samples, (window-1)/2.
  double groupDelaySamples() const noexcept { return 0.5 * (window_ - 1); }
  /// Group delay in seconds at `rate_hz`.
  double groupDelaySeconds(double rate_hz) const noexcept { return groupDelaySamples() / rate_hz; }

 private:
  int window_;
  std::vector<double> ring_;
  int head_ = 0;
  int count_ = 0;
  double sum_ = 0.0;
  double value_ = 0.0;
};

/// The causal moving average of a whole record: y[i] = mean(x[max(0,i-N+1)..i]).
/// @throws petmoco::ConfigError if window < 1.
std::vector<double> movingAverage(const std::vector<double>& x, int window);

}  // namespace petmoco::filter
