// SPDX-License-Identifier: MIT
// Loop period and compute-time statistics in fixed log-linear histograms (no allocation).
#pragma once

#include <array>
#include <cstdint>

namespace petmoco::rt {

/// Histogram of non-negative durations (ns) with fixed log-linear buckets: values below 64 ns are
/// exact; above, each power of two is split into 32 buckets, so a reported percentile is within
/// 1/64 (1.6 %) of a value in its bucket. Covers up to 2^40 ns (about 18 minutes); larger values
/// fall in the top bucket (max() stays exact). record() is O(1) and allocation-free.
class DurationHistogram {
 public:
  static constexpr int kSubBits = 5;
  static constexpr int kSub = 1 << kSubBits;  // 32 buckets per octave
  static constexpr int kMaxExponent = 40;
  static constexpr int kBuckets = 2 * kSub + (kMaxExponent - kSubBits - 1) * kSub;

  void record(std::int64_t value_ns) noexcept;
  void reset() noexcept;
  std::uint64_t count() const noexcept { return count_; }
  std::int64_t min() const noexcept { return count_ ? min_ : 0; }
  std::int64_t max() const noexcept { return count_ ? max_ : 0; }
  double mean() const noexcept {
    return count_ ? static_cast<double>(sum_) / static_cast<double>(count_) : 0.0;
  }
  /// The q-quantile (0 <= q <= 1): the midpoint of the bucket holding the ceil(q n)-th smallest
  /// value, clamped to [min, max]. 0 when empty.
  std::int64_t quantile(double q) const noexcept;

  static int bucketOf(std::int64_t value_ns) noexcept;
  static std::int64_t bucketLow(int bucket) noexcept;
  static std::int64_t bucketHigh(int bucket) noexcept;  ///< Exclusive.

 private:
  std::array<std::uint32_t, kBuckets> counts_{};
  std::uint64_t count_ = 0;
  std::int64_t min_ = 0;
  std::int64_t max_ = 0;
  std::int64_t sum_ = 0;
};

/// A summary in microseconds, for printing.
struct StatsSummary {
  std::uint64_t count = 0;
  double p50_us = 0.0, p99_us = 0.0, max_us = 0.0, min_us = 0.0, mean_us = 0.0;
};

StatsSummary summarize(const DurationHistogram& histogram) noexcept;

/// Per-loop statistics: the period between cycle starts and the compute time of each cycle, plus
/// the count of cycles that started after their deadline's next period (overruns).
struct LoopStats {
  DurationHistogram period;
  DurationHistogram compute;
  /// |period - nominal period|: the period jitter at the histogram's relative resolution (the
  /// period histogram itself has 16 us buckets around 1 ms).
  DurationHistogram period_error;
  /// Actual start - deadline (wake-up latency), for absolute-deadline loops.
  DurationHistogram lateness;
  std::uint64_t overruns = 0;  ///< Deadlines skipped because a cycle ran past the next one.

  void reset() noexcept {
    period.reset();
    period_error.reset();
    compute.reset();
    lateness.reset();
    overruns = 0;
  }
};

}  // namespace petmoco::rt
