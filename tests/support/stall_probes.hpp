// SPDX-License-Identifier: MIT
// Test and bench helper: probes that see stalls of the machine itself (a virtual machine's stolen
// time, a higher-priority task), so that a wall-clock measurement can leave them out.
#pragma once

#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace petmoco::test {

/// Stalls of the machine itself: one SCHED_FIFO probe thread per CPU (pinned), each asking to
/// wake every millisecond; a wake-up more than 3 ms late is an interval in which that CPU ran
/// nothing of ours (a virtual machine's stolen time, a higher-priority task). A measured interval
/// that overlaps such a stall says nothing about the code under test; callers leave it out and
/// report how many they left out. The probes need SCHED_FIFO (they run unprivileged too, but then
/// see the load of other processes as stalls as well).
class StallProbes {
 public:
  using Clock = std::chrono::steady_clock;
  StallProbes() {
    const long cpus = ::sysconf(_SC_NPROCESSORS_ONLN);
    for (long cpu = 0; cpu < std::max(1L, cpus); ++cpu) {
      threads_.emplace_back([this, cpu] { run(static_cast<int>(cpu)); });
    }
  }
  ~StallProbes() {
    stop_ = true;
    for (auto& t : threads_) t.join();
  }
  /// True if [from, to] overlaps a stall seen on any CPU.
  bool stalled(Clock::time_point from, Clock::time_point to) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [a, b] : stalls_) {
      if (a < to && b > from) return true;
    }
    return false;
  }
  std::size_t count() {
    std::lock_guard<std::mutex> lock(mutex_);
    return stalls_.size();
  }
  std::chrono::nanoseconds total() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::chrono::nanoseconds sum{0};
    for (const auto& [a, b] : stalls_) sum += b - a;
    return sum;
  }

 private:
  void run(int cpu) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    pthread_setaffinity_np(pthread_self(), sizeof set, &set);
    sched_param p{};
    p.sched_priority = 60;
    pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
    auto next = Clock::now();
    while (!stop_.load()) {
      next += std::chrono::milliseconds(1);
      std::this_thread::sleep_until(next);
      const auto now = Clock::now();
      if (now - next > std::chrono::milliseconds(3)) {
        std::lock_guard<std::mutex> lock(mutex_);
        stalls_.emplace_back(next, now);
      }
      if (now - next > std::chrono::milliseconds(50)) next = now;
    }
  }
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::vector<std::pair<Clock::time_point, Clock::time_point>> stalls_;
  std::vector<std::thread> threads_;
};

}  // namespace petmoco::test
