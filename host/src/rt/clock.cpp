// SPDX-License-Identifier: MIT
// SteadyClock on CLOCK_MONOTONIC with absolute-deadline sleeps; SimulatedClock.
#include "petmoco/rt/clock.hpp"

#include <cerrno>
#include <ctime>

namespace petmoco::rt {
namespace {

constexpr std::int64_t kNsPerS = 1'000'000'000;

}  // namespace

std::int64_t SteadyClock::nowNs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

void SteadyClock::sleepUntilNs(std::int64_t deadline_ns) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(deadline_ns % kNsPerS);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

void SimulatedClock::sleepUntilNs(std::int64_t deadline_ns) noexcept {
  std::int64_t now = now_ns_.load(std::memory_order_acquire);
  while (deadline_ns > now &&
         !now_ns_.compare_exchange_weak(now, deadline_ns, std::memory_order_acq_rel)) {
  }
}

void SimulatedClock::advanceNs(std::int64_t dt_ns) noexcept {
  if (dt_ns > 0) now_ns_.fetch_add(dt_ns, std::memory_order_acq_rel);
}

}  // namespace petmoco::rt
