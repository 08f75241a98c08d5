// SPDX-License-Identifier: MIT
// The UR3 head-replay component: every replay step (the paper: 16.7 ms) the newest UR3 state, the
// head-replay controller, one speedl. The same code runs in the lock-step lab and in
// petmoco-replay.
#pragma once

#include <cstddef>
#include <cstdint>

#include "petmoco/control/head_replay.hpp"
#include "petmoco/control/io.hpp"

namespace petmoco::app {

/// Settings of the replay loop.
struct HeadReplayLoopConfig {
  double speedl_acceleration_m_s2 = 10.0;  ///< speedl a (docs/ur.md: the ramp-lag model)
  double speedl_time_s = 2.0 / 60.0;       ///< speedl t: two steps, so one late step is bridged
  double stop_acceleration_m_s2 = 2.0;     ///< stopl a when the robot's stream goes stale
  /// No new robot state for this long, or a step later than one replay period plus this (the
  /// process stalled): stopl, and the loop stays stopped (latched).
  std::int64_t stale_ns = 50'000'000;
};

/// Why the replay loop stopped (latched).
enum class HeadReplayStop : std::uint8_t {
  kNone,
  kRobotStateStale,   ///< no new robot state within stale_ns
  kLoopStall,         ///< the loop ran later than one period + stale_ns after its previous step
  kNonFiniteCommand,  ///< the controller produced NaN or infinity
};
const char* toString(HeadReplayStop reason) noexcept;

/// What one step did (the replay log's row).
struct HeadReplayStep {
  std::int64_t t_ns = 0;
  std::size_t step = 0;
  bool fresh = false;              ///< a new robot state arrived since the previous step
  control::RobotState state;       ///< the state used (x_m, x_dot_m)
  control::DesiredState desired;   ///< x_d, x_dot_d of this step's sample
  control::HeadReplayTerms terms;  ///< prediction, e_x, x_dot_c
  control::RobotCommand command;   ///< what was sent
  bool sent = false;
};

/// Runs the paper's UR3 controller step by step on a RobotIo (UrRobotIo over the in-process
/// connection or the socket client). It never waits: each step takes the newest state.
class HeadReplayLoop {
 public:
  /// `controller` must outlive the loop.
  explicit HeadReplayLoop(const control::HeadReplayController& controller,
                          HeadReplayLoopConfig config = {}) noexcept;

  /// Step k at now_ns. Before the first robot state nothing is sent. Allocation-free, never
  /// throws.
  const HeadReplayStep& runOnce(control::RobotIo& robot, std::size_t k,
                                std::int64_t now_ns) noexcept;

  const HeadReplayStep& last() const noexcept { return step_; }
  /// A stop latched (the loop only sends stopl from then on): the robot's stream went stale, the
  /// loop itself stalled (a step came more than one period + stale_ns after the previous one:
  /// after a stall the replay would jump ahead in the trajectory) or the command was not finite.
  bool stopped() const noexcept { return stopped_ != HeadReplayStop::kNone; }
  HeadReplayStop stopReason() const noexcept { return stopped_; }
  const HeadReplayLoopConfig& config() const noexcept { return config_; }

 private:
  const control::HeadReplayController* controller_;
  HeadReplayLoopConfig config_;
  HeadReplayStep step_;
  control::RobotState state_;
  bool have_state_ = false;
  std::int64_t last_fresh_ns_ = 0;
  std::int64_t last_step_ns_ = 0;
  bool have_step_ = false;
  HeadReplayStop stopped_ = HeadReplayStop::kNone;
};

}  // namespace petmoco::app
