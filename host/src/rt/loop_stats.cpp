// SPDX-License-Identifier: MIT
// Log-linear duration histogram and its percentiles.
#include "petmoco/rt/loop_stats.hpp"

#include <algorithm>
#include <cmath>

namespace petmoco::rt {
namespace {

int highestBit(std::uint64_t v) noexcept {
  int b = -1;
  while (v != 0) {
    v >>= 1;
    ++b;
  }
  return b;
}

}  // namespace

// Buckets 0 .. 2*kSub-1 hold the values 0 .. 2*kSub-1 exactly (64 values). For v >= 2*kSub with
// highest bit e (e >= kSubBits+1), the bucket is (e - kSubBits + 1) * kSub + the kSubBits bits
// below the highest one: octave e contributes kSub buckets of width 2^(e-kSubBits).
int DurationHistogram::bucketOf(std::int64_t value_ns) noexcept {
  if (value_ns < 0) value_ns = 0;
  const auto v = static_cast<std::uint64_t>(value_ns);
  if (v < std::uint64_t{2} * kSub) return static_cast<int>(v);
  int e = highestBit(v);
  if (e >= kMaxExponent) return kBuckets - 1;
  const int sub = static_cast<int>((v >> (e - kSubBits)) & (kSub - 1));
  return (e - kSubBits + 1) * kSub + sub;
}

std::int64_t DurationHistogram::bucketLow(int bucket) noexcept {
  if (bucket < 2 * kSub) return bucket;
  const int e = bucket / kSub + kSubBits - 1;
  const int sub = bucket % kSub;
  return (static_cast<std::int64_t>(kSub + sub)) << (e - kSubBits);
}

std::int64_t DurationHistogram::bucketHigh(int bucket) noexcept {
  if (bucket < 2 * kSub) return bucket + 1;
  const int e = bucket / kSub + kSubBits - 1;
  return bucketLow(bucket) + (std::int64_t{1} << (e - kSubBits));
}

void DurationHistogram::record(std::int64_t value_ns) noexcept {
  if (value_ns < 0) value_ns = 0;
  ++counts_[static_cast<std::size_t>(bucketOf(value_ns))];
  if (count_ == 0) {
    min_ = max_ = value_ns;
  } else {
    min_ = std::min(min_, value_ns);
    max_ = std::max(max_, value_ns);
  }
  ++count_;
  sum_ += value_ns;
}

void DurationHistogram::reset() noexcept {
  counts_.fill(0);
  count_ = 0;
  min_ = max_ = sum_ = 0;
}

std::int64_t DurationHistogram::quantile(double q) const noexcept {
  if (count_ == 0) return 0;
  q = std::clamp(q, 0.0, 1.0);
  auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_)));
  rank = std::max<std::uint64_t>(rank, 1);
  std::uint64_t seen = 0;
  for (int b = 0; b < kBuckets; ++b) {
    seen += counts_[static_cast<std::size_t>(b)];
    if (seen >= rank) {
      const std::int64_t mid = b < 2 * kSub ? b : (bucketLow(b) + bucketHigh(b) - 1) / 2;
      return std::clamp(mid, min_, max_);
    }
  }
  return max_;
}

StatsSummary summarize(const DurationHistogram& h) noexcept {
  StatsSummary s;
  s.count = h.count();
  s.p50_us = static_cast<double>(h.quantile(0.5)) * 1e-3;
  s.p99_us = static_cast<double>(h.quantile(0.99)) * 1e-3;
  s.max_us = static_cast<double>(h.max()) * 1e-3;
  s.min_us = static_cast<double>(h.min()) * 1e-3;
  s.mean_us = h.mean() * 1e-3;
  return s;
}

}  // namespace petmoco::rt
