// SPDX-License-Identifier: MIT
// One clock interface for the real monotonic clock (absolute-deadline sleeps) and a simulated one.
#pragma once

#include <atomic>
#include <cstdint>

namespace petmoco::rt {

/// A monotonic clock in nanoseconds with an absolute-deadline sleep.
class Clock {
 public:
  virtual ~Clock() = default;
  /// Current time (ns). Monotonic.
  virtual std::int64_t nowNs() noexcept = 0;
  /// Returns once nowNs() >= deadline_ns (immediately if already past).
  virtual void sleepUntilNs(std::int64_t deadline_ns) noexcept = 0;
};

/// CLOCK_MONOTONIC; sleepUntilNs is clock_nanosleep(TIMER_ABSTIME), retried on EINTR, so the
/// loop's deadlines do not drift with the compute time or late wake-ups.
class SteadyClock final : public Clock {
 public:
  std::int64_t nowNs() noexcept override;
  void sleepUntilNs(std::int64_t deadline_ns) noexcept override;
};

/// Simulated time: nowNs() is a counter that advances only when told. sleepUntilNs jumps time to
/// the deadline (never backwards), so a single-threaded PeriodicTask on it runs as fast as the CPU
/// allows with exact periods. Thread-safe reads; advance from one thread.
class SimulatedClock final : public Clock {
 public:
  explicit SimulatedClock(std::int64_t start_ns = 0) noexcept : now_ns_(start_ns) {}
  std::int64_t nowNs() noexcept override { return now_ns_.load(std::memory_order_acquire); }
  void sleepUntilNs(std::int64_t deadline_ns) noexcept override;
  /// Moves time forward by dt_ns (>= 0; negative values are ignored).
  void advanceNs(std::int64_t dt_ns) noexcept;
  void setNs(std::int64_t t_ns) noexcept { now_ns_.store(t_ns, std::memory_order_release); }

 private:
  std::atomic<std::int64_t> now_ns_;
};

}  // namespace petmoco::rt
