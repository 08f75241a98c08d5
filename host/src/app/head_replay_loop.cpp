// SPDX-License-Identifier: MIT
// The UR3 head-replay component.
#include "petmoco/app/head_replay_loop.hpp"

namespace petmoco::app {

HeadReplayLoop::HeadReplayLoop(const control::HeadReplayController& controller,
                               HeadReplayLoopConfig config) noexcept
    : controller_(&controller), config_(config) {}

const HeadReplayStep& HeadReplayLoop::runOnce(control::RobotIo& robot, std::size_t k,
                                              std::int64_t now_ns) noexcept {
  HeadReplayStep& s = step_;
  s.t_ns = now_ns;
  s.step = k;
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
  if (!stopped_ && now_ns - last_fresh_ns_ > config_.stale_ns) stopped_ = true;
  if (stopped_) {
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
      stopped_ = true;
      s.command.kind = control::RobotCommand::Kind::kStop;
      s.command.twist.setZero();
      s.command.acceleration_m_s2 = config_.stop_acceleration_m_s2;
    }
  }
  s.sent = robot.send(s.command);
  return s;
}

}  // namespace petmoco::app
