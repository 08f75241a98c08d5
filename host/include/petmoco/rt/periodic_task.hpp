// SPDX-License-Identifier: MIT
// A periodic loop on absolute deadlines (deadline k = start + k * period) with period and
// compute-time statistics.
#pragma once

#include <atomic>
#include <cstdint>

#include "petmoco/rt/clock.hpp"
#include "petmoco/rt/loop_stats.hpp"

namespace petmoco::rt {

/// Runs a body once per period on absolute deadlines: the k-th cycle starts at start + k period,
/// so compute time and wake-up latency never accumulate into drift. If a cycle runs past the next
/// deadline, the missed deadlines are skipped (counted in LoopStats::overruns) and the loop resumes
/// on the same grid. The loop itself allocates nothing; the body must not either.
class PeriodicTask {
 public:
  /// `clock` must outlive the task. @throws petmoco::ConfigError if period_ns <= 0.
  PeriodicTask(Clock& clock, std::int64_t period_ns);

  /// Runs until `stop` becomes true, `max_cycles` cycles have run (0 = unlimited), or the body
  /// returns false. The body is called as body(deadline_ns) -> bool. Returns the cycles run.
  template <typename Body>
  std::uint64_t run(Body&& body, const std::atomic<bool>& stop, std::uint64_t max_cycles = 0) {
    std::int64_t deadline = clock_->nowNs() + period_ns_;
    std::int64_t previous_start = -1;
    std::uint64_t cycles = 0;
    while (!stop.load(std::memory_order_relaxed) && (max_cycles == 0 || cycles < max_cycles)) {
      clock_->sleepUntilNs(deadline);
      const std::int64_t start = clock_->nowNs();
      stats_.lateness.record(start - deadline);
      if (previous_start >= 0) {
        const std::int64_t period = start - previous_start;
        stats_.period.record(period);
        stats_.period_error.record(period > period_ns_ ? period - period_ns_ : period_ns_ - period);
      }
      previous_start = start;
      const bool keep_going = body(deadline);
      const std::int64_t end = clock_->nowNs();
      stats_.compute.record(end - start);
      ++cycles;
      if (!keep_going) break;
      deadline += period_ns_;
      if (end >= deadline) {
        // Skip to the first deadline after `end`, staying on the grid.
        const std::int64_t missed = (end - deadline) / period_ns_ + 1;
        stats_.overruns += static_cast<std::uint64_t>(missed);
        deadline += missed * period_ns_;
      }
    }
    return cycles;
  }

  std::int64_t periodNs() const noexcept { return period_ns_; }
  const LoopStats& stats() const noexcept { return stats_; }
  LoopStats& stats() noexcept { return stats_; }

 private:
  Clock* clock_;
  std::int64_t period_ns_;
  LoopStats stats_;
};

/// Makes the calling thread SCHED_FIFO at `priority` and locks memory if permitted. Returns false
/// (and changes nothing) without the privilege; the loops then run at normal priority.
bool tryRealtimePriority(int priority) noexcept;

}  // namespace petmoco::rt
