// SPDX-License-Identifier: MIT
// The UR3 head-replay component.
#include "petmoco/app/head_replay_loop.hpp"

namespace petmoco::app {

const char* toString(HeadReplayStop reason) noexcept {
  switch (reason) {
    case HeadReplayStop::kNone:
      return "none";
    case HeadReplayStop::kRobotStateStale:
      return "the robot's stream went stale";
    case HeadReplayStop::kLoopStall:
      return "the replay loop stalled";
    case HeadReplayStop::kNonFiniteCommand:
      return "non-finite command";
  }
  return "?";
}

HeadReplayLoop::HeadReplayLoop(const control::HeadReplayController& controller,
                               HeadReplayLoopConfig config) noexcept
    : controller_(&controller), config_(config) {}

const HeadReplayStep& HeadReplayLoop::runOnce(control::RobotIo& robot, std::size_t k,
                                              std::int64_t now_ns) noexcept {
  HeadReplayStep& s = step_;
  s.t_ns = now_ns;
  s.step = k;
  // A step far later than its period: the process was stopped or starved. The state that arrives
  // now is fresh, but the replay has jumped ahead in the trajectory; stop before using it.
  const auto period_ns = static_cast<std::int64_t>(controller_->config().period_s * 1e9);
  if (stopped_ == HeadReplayStop::kNone && have_step_ &&
      now_ns - last_step_ns_ > period_ns + config_.stale_ns) {
    stopped_ = HeadReplayStop::kLoopStall;
  }
  last_step_ns_ = now_ns;
  have_step_ = true;
  s.fresh = robot.waitForState(state_, 0);
  if (s.fresh) {
    have_state_ = true;
    last_fresh_ns_ = now_ns;
  }
  s.state = state_;
  s.desired = controller_->desired(k);
  s.sent = false;
  if (!have_state_) {
    s.command = control::RobotCommand{};
    return s;
  }
  if (stopped_ == HeadReplayStop::kNone && now_ns - last_fresh_ns_ > config_.stale_ns) {
    stopped_ = HeadReplayStop::kRobotStateStale;
  }
  if (stopped()) {
    s.command.kind = control::RobotCommand::Kind::kStop;
    s.command.twist.setZero();
    s.command.acceleration_m_s2 = config_.stop_acceleration_m_s2;
    s.command.time_s = 0.0;
  } else {
    s.terms = controller_->step(k, state_.tcp, state_.tcp_twist);
    s.command.kind = control::RobotCommand::Kind::kSpeedl;
    s.command.twist = s.terms.xdot_c;
    s.command.acceleration_m_s2 = config_.speedl_acceleration_m_s2;
    s.command.time_s = config_.speedl_time_s;
    if (!s.command.twist.allFinite()) {
      stopped_ = HeadReplayStop::kNonFiniteCommand;
      s.command.kind = control::RobotCommand::Kind::kStop;
      s.command.twist.setZero();
      s.command.acceleration_m_s2 = config_.stop_acceleration_m_s2;
    }
  }
  s.sent = robot.send(s.command);
  return s;
}

}  // namespace petmoco::app
