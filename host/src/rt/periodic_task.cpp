// SPDX-License-Identifier: MIT
// PeriodicTask construction and the optional real-time priority.
#include "petmoco/rt/periodic_task.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <string>

#include "petmoco/error.hpp"

namespace petmoco::rt {

PeriodicTask::PeriodicTask(Clock& clock, std::int64_t period_ns)
    : clock_(&clock), period_ns_(period_ns) {
  if (period_ns <= 0) {
    throw ConfigError("PeriodicTask: period must be positive, got " + std::to_string(period_ns) +
                      " ns");
  }
}

bool tryRealtimePriority(int priority) noexcept {
  sched_param param{};
  param.sched_priority = priority;
  if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) != 0) return false;
  mlockall(MCL_CURRENT | MCL_FUTURE);  // best effort
  return true;
}

}  // namespace petmoco::rt
