// SPDX-License-Identifier: MIT
// UrController: program semantics (speedl/stopl/speedj/stopj), Jacobian solve, servo lag, safety.
#include "petmoco/ursim/controller.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "petmoco/kin/pose.hpp"

namespace petmoco::ursim {
namespace {

constexpr double kEps = 1e-12;

Vector6 toVec(const std::array<double, 6>& a) {
  Vector6 v;
  for (int i = 0; i < 6; ++i) v(i) = a[static_cast<std::size_t>(i)];
  return v;
}
std::array<double, 6> toArr(const Vector6& v) {
  std::array<double, 6> a{};
  for (int i = 0; i < 6; ++i) a[static_cast<std::size_t>(i)] = v(i);
  return a;
}

// Exact response over one step of a first-order lag y' = (u - y)/tau to an input that moves
// linearly from u0 to u1; returns y1 and writes dy/dt at the end of the step. Without a lag the
// output is the input and its rate the commanded one at the end of the step (u1dot).
double lagStep(double y0, double u0, double u1, double u1dot, double dt, double tau, double& ydot) {
  if (tau < 1e-9) {
    ydot = u1dot;
    return u1;
  }
  const double s = (u1 - u0) / dt;
  const double e = std::exp(-dt / tau);
  const double y1 = u1 - s * tau + (y0 - u0 + s * tau) * e;
  ydot = (u1 - y1) / tau;
  return y1;
}

}  // namespace

std::string_view stopReasonName(StopReason r) noexcept {
  switch (r) {
    case StopReason::kNone:
      return "none";
    case StopReason::kJointSpeedLimit:
      return "joint speed limit";
    case StopReason::kJointPositionLimit:
      return "joint position limit";
    case StopReason::kSingularity:
      return "singularity";
    case StopReason::kInjectedProtectiveStop:
      return "protective stop (injected)";
    case StopReason::kEmergencyStop:
      return "emergency stop";
  }
  return "?";
}

void ServoStep::at(double t, Vector6& q, Vector6& qd) const noexcept {
  const double tt = std::clamp(t - t0, 0.0, dt);
  if (!(dt > 0.0) || !(tt > 0.0)) {
    q = q0;
    qd = qd0;
    return;
  }
  for (int i = 0; i < 6; ++i) {
    double rate = 0.0;
    const double u_t = q_target0(i) + (q_target1(i) - q_target0(i)) * (tt / dt);
    const double u_dot = tt >= dt ? qd_target1(i) : (q_target1(i) - q_target0(i)) / dt;
    q(i) = lagStep(q0(i), q_target0(i), u_t, u_dot, tt, tau, rate);
    qd(i) = rate;
  }
}

UrController::UrController(ControllerConfig config)
    : config_(config), kin_(robotSpec(config.robot), fromToolVector(config.tcp)) {
  if (std::isnan(config_.q_initial[0])) config_.q_initial = kin_.spec().q_home;
  q_ = toVec(config_.q_initial);
  q_ref_ = q_;
  last_step_.q0 = q_;
  last_step_.q_target0 = q_;
  last_step_.q_target1 = q_;
  qd_.setZero();
  qd_ref_.setZero();
  v_ref_.setZero();
  updateState();
}

void UrController::logLine(std::string message) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(3);
  os << "[t=" << time_ << "] " << message;
  log_.push_back(os.str());
  if (log_.size() > 256) log_.pop_front();
  if (!sink_) return;
  // Rate limit: a client sending thousands of bad lines must not flood the log.
  if (time_ - sink_window_start_ >= 1.0) {
    if (sink_suppressed_ > 0) {
      std::ostringstream note;
      note.setf(std::ios::fixed);
      note.precision(3);
      note << "[t=" << time_ << "] (" << sink_suppressed_ << " log lines suppressed in the last "
           << "second: more than " << kSinkLinesPerSecond << " per second)";
      sink_(note.str());
    }
    sink_window_start_ = time_;
    sink_lines_in_window_ = 0;
    sink_suppressed_ = 0;
  }
  if (sink_lines_in_window_ < kSinkLinesPerSecond) {
    ++sink_lines_in_window_;
    sink_(log_.back());
  } else {
    ++sink_suppressed_;
  }
}

void UrController::reject(std::string_view line, std::string_view why) {
  ++rejected_;
  std::string shown(line.substr(0, kShownLineBytes));
  while (!shown.empty() && (shown.back() == '\n' || shown.back() == '\r')) shown.pop_back();
  if (line.size() > kShownLineBytes) shown += "... (" + std::to_string(line.size()) + " bytes)";
  logLine("error: rejected script '" + shown + "': " + std::string(why));
}

void UrController::submitScript(std::string_view line) {
  if (collectProgramLine(line, time_)) return;
  pending_.push_back(Pending{time_ + config_.command_latency_s, std::string(line)});
}

void UrController::submitScript(std::string_view line, double arrival_s) {
  if (collectProgramLine(line, arrival_s)) return;
  pending_.push_back(Pending{arrival_s + config_.command_latency_s, std::string(line)});
}

void UrController::abortProgram() noexcept {
  // Velocity stays continuous: kNone in joint space decelerates what is left (see runProgram).
  control_.running = false;
  watchdog_.armed = false;  // "all watchdogs are removed on program stop"
  program_ = Program::kNone;
  space_ = Space::kJoint;
  t_end_ = std::numeric_limits<double>::infinity();
}

void UrController::protectiveStop(StopReason reason, const std::string& detail) {
  if (protective_stop_ || emergency_stop_) return;
  protective_stop_ = true;
  protective_stop_time_ = time_;
  stop_reason_ = reason;
  abortProgram();
  space_ = Space::kJoint;
  logLine("protective stop: " + std::string(stopReasonName(reason)) +
          (detail.empty() ? "" : " (" + detail + ")"));
}

void UrController::injectProtectiveStop() {
  protectiveStop(StopReason::kInjectedProtectiveStop, "");
}

void UrController::injectEmergencyStop() {
  if (emergency_stop_) return;
  emergency_stop_ = true;
  stop_reason_ = StopReason::kEmergencyStop;
  abortProgram();
  space_ = Space::kJoint;
  logLine("emergency stop pressed");
}

void UrController::releaseEmergencyStop() {
  if (!emergency_stop_) return;
  emergency_stop_ = false;
  protective_stop_ = false;
  power_ = Power::kOff;
  logLine("emergency stop released; robot powered off");
}

bool UrController::unlockProtectiveStop() {
  if (!protective_stop_ || emergency_stop_) return false;
  if (time_ - protective_stop_time_ < config_.unlock_delay_s) return false;
  protective_stop_ = false;
  logLine("protective stop unlocked");
  return true;
}

void UrController::powerOn() {
  if (!emergency_stop_ && power_ == Power::kOff) power_ = Power::kIdle;
}
void UrController::brakeRelease() {
  if (!emergency_stop_ && power_ == Power::kIdle) power_ = Power::kRunning;
}
void UrController::powerOff() {
  abortProgram();
  qd_ref_.setZero();
  v_ref_.setZero();
  power_ = Power::kOff;
}

void UrController::execute(const ScriptCommand& c, std::string_view line) {
  switch (c.kind) {
    case ScriptKind::kEmpty:
      return;
    case ScriptKind::kPowerOn:
      powerOn();
      brakeRelease();
      ++accepted_;
      return;
    case ScriptKind::kPowerOff:
      powerOff();
      ++accepted_;
      return;
    case ScriptKind::kUnlockProtectiveStop:
      if (!unlockProtectiveStop()) {
        reject(line, "cannot unlock protective stop now");
      } else {
        ++accepted_;
      }
      return;
    default:
      break;
  }
  if (emergency_stop_) return reject(line, "robot is emergency stopped");
  if (protective_stop_) return reject(line, "robot is protective stopped");
  if (power_ != Power::kRunning) return reject(line, "robot is not running (power off or brakes)");
  if (c.kind == ScriptKind::kMoveJ) {
    if (startMoveJ(c, line)) ++accepted_;
    return;
  }
  ++accepted_;
  // A new top-level statement replaces the running program (also the RTDE control program).
  if (control_.running) stopControlProgram("replaced by a new program");
  startMotion(c);
}

void UrController::startMotion(const ScriptCommand& c) {
  const bool cartesian = c.kind == ScriptKind::kSpeedL || c.kind == ScriptKind::kStopL;
  if (cartesian && space_ != Space::kCartesian) {
    v_ref_ = kin_.jacobian(q_ref_) * qd_ref_;
    x_ref_ = kin_.forward(q_ref_);
    space_ = Space::kCartesian;
  } else if (!cartesian) {
    space_ = Space::kJoint;
  }
  target_ = toVec(c.vector);
  a_lin_ = c.a;
  a_rot_ = c.a_rot > 0.0 ? c.a_rot : c.a;
  t_end_ = c.has_t ? time_ + c.t : std::numeric_limits<double>::infinity();
  returns_at_speed_ = !c.has_t;
  switch (c.kind) {
    case ScriptKind::kSpeedL:
      program_ = Program::kSpeedL;
      break;
    case ScriptKind::kStopL:
      program_ = Program::kStopL;
      break;
    case ScriptKind::kSpeedJ:
      program_ = Program::kSpeedJ;
      break;
    case ScriptKind::kStopJ:
      program_ = Program::kStopJ;
      break;
    default:
      break;
  }
}

bool UrController::startMoveJ(const ScriptCommand& c, std::string_view line) {
  // Only from rest: blending into a running motion is not modelled.
  if (qd_ref_.cwiseAbs().maxCoeff() > 1e-9 || v_ref_.cwiseAbs().maxCoeff() > 1e-9) {
    reject(line, "movej while the robot moves is not supported by the simulator");
    return false;
  }
  const Vector6 q1 = toVec(c.vector);
  const auto& spec = kin_.spec();
  for (int i = 0; i < 6; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (q1(i) < spec.q_min[k] || q1(i) > spec.q_max[k]) {
      reject(line, "movej target outside the joint limits");
      return false;
    }
  }
  move_q0_ = q_ref_;
  move_dq_ = q1 - q_ref_;
  move_d_ = move_dq_.cwiseAbs().maxCoeff();  // the leading joint's distance
  move_v_ = c.v;
  move_a_ = c.a;
  if (c.has_t) {
    // With t, v and a are not used: a symmetric trapezoid of thirds (accelerate, cruise, brake).
    move_v_ = 1.5 * move_d_ / c.t;
    move_a_ = 4.5 * move_d_ / (c.t * c.t);
  }
  move_ta_ = move_v_ / move_a_;
  if (!(move_d_ > 0.0)) {  // already there
    move_ta_ = move_T_ = 0.0;
  } else if (move_d_ < move_v_ * move_ta_) {  // never reaches v: triangular
    move_ta_ = std::sqrt(move_d_ / move_a_);
    move_v_ = move_a_ * move_ta_;
    move_T_ = 2.0 * move_ta_;
  } else {
    move_T_ = move_d_ / move_v_ + move_ta_;
  }
  move_start_ = time_;
  space_ = Space::kJoint;
  program_ = Program::kMoveJ;
  t_end_ = std::numeric_limits<double>::infinity();
  return true;
}

void UrController::runMoveJ(double dt) noexcept {
  const double tau = std::min(time_ + dt - move_start_, move_T_);
  double s = 0.0, sd = 0.0;
  if (tau < move_ta_) {
    s = 0.5 * move_a_ * tau * tau;
    sd = move_a_ * tau;
  } else if (tau < move_T_ - move_ta_) {
    s = move_v_ * (tau - 0.5 * move_ta_);
    sd = move_v_;
  } else {
    const double r = move_T_ - tau;
    s = move_d_ - 0.5 * move_a_ * r * r;
    sd = move_a_ * r;
  }
  const double f = move_d_ > 0.0 ? 1.0 / move_d_ : 0.0;
  const Vector6 q_new =
      tau >= move_T_ ? Vector6(move_q0_ + move_dq_) : Vector6(move_q0_ + move_dq_ * (s * f));
  qd_mean_ = (q_new - q_ref_) / dt;
  qd_ref_ = tau >= move_T_ ? Vector6::Zero() : Vector6(move_dq_ * (sd * f));
  if (tau >= move_T_) program_ = Program::kNone;
}

void UrController::rampCartesian(const Vector6& target, double a_lin, double a_rot,
                                 double dt) noexcept {
  // Linear in twist space, position and orientation synchronised (SW >= 3.2); v_mean_ is the
  // exact mean over the step, also when the ramp ends inside it.
  const Vector6 d = target - v_ref_;
  const double tl = d.head<3>().norm() / a_lin;
  const double tr = d.tail<3>().norm() / a_rot;
  const double t = std::max(tl, tr);
  if (t <= dt) {
    v_mean_ = target - d * (0.5 * t / dt);
    v_ref_ = target;
  } else {
    v_mean_ = v_ref_ + d * (0.5 * dt / t);
    v_ref_ += d * (dt / t);
  }
}

void UrController::rampJoint(const Vector6& target, double a, double dt) noexcept {
  const Vector6 d = target - qd_ref_;
  const double t = d.cwiseAbs().maxCoeff() / a;
  if (t <= dt) {
    qd_mean_ = target - d * (0.5 * t / dt);
    qd_ref_ = target;
  } else {
    qd_mean_ = qd_ref_ + d * (0.5 * dt / t);
    qd_ref_ += d * (dt / t);
  }
}

void UrController::decelerateJoints(double a, double dt) noexcept {
  space_ = Space::kJoint;
  rampJoint(Vector6::Zero(), a, dt);
}

void UrController::runProgram(double dt) {
  const double end_decel_lin =
      config_.program_end_deceleration > 0.0 ? config_.program_end_deceleration : a_lin_;
  const double end_decel_rot =
      config_.program_end_deceleration > 0.0 ? config_.program_end_deceleration : a_rot_;
  switch (program_) {
    case Program::kSpeedL:
      if (time_ >= t_end_ - kEps || (returns_at_speed_ && v_ref_ == target_)) {
        // The speedl returned and the program ended: the robot stops.
        program_ = Program::kStopL;
        target_.setZero();
        a_lin_ = end_decel_lin;
        a_rot_ = end_decel_rot;
        t_end_ = std::numeric_limits<double>::infinity();
        rampCartesian(target_, a_lin_, a_rot_, dt);
      } else {
        rampCartesian(target_, a_lin_, a_rot_, dt);
      }
      break;
    case Program::kStopL:
      rampCartesian(Vector6::Zero(), a_lin_, a_rot_, dt);
      if (v_ref_.isZero(0.0)) program_ = Program::kNone;
      break;
    case Program::kSpeedJ:
      if (time_ >= t_end_ - kEps || (returns_at_speed_ && qd_ref_ == target_)) {
        program_ = Program::kStopJ;
        target_.setZero();
        t_end_ = std::numeric_limits<double>::infinity();
      }
      rampJoint(program_ == Program::kStopJ ? Vector6::Zero() : target_, a_lin_, dt);
      break;
    case Program::kStopJ:
      rampJoint(Vector6::Zero(), a_lin_, dt);
      if (qd_ref_.isZero(0.0)) program_ = Program::kNone;
      break;
    case Program::kMoveJ:
      runMoveJ(dt);
      break;
    case Program::kNone:
      space_ = Space::kJoint;
      rampJoint(Vector6::Zero(), config_.protective_stop_deceleration, dt);
      break;
  }
}

void UrController::step() {
  const double dt = config_.period_s;
  // 1. Lines received before this cycle (plus the latency) take effect now, in order.
  while (!pending_.empty() && time_ > pending_.front().due + 1e-9) {
    const Pending p = std::move(pending_.front());
    pending_.pop_front();
    if (p.line.rfind("def ", 0) == 0) {
      startProgram(p.line);
      continue;
    }
    ScriptCommand cmd;
    std::string error;
    if (!parseScriptLine(p.line, cmd, error)) {
      reject(p.line, error);
      continue;
    }
    execute(cmd, p.line);
  }

  applyRegisterWrites();  // RTDE inputs received before this cycle, likewise

  // 2. The program (or a stop) sets the commanded joint velocity for the end of this cycle.
  const Vector6 qd_ref_old = qd_ref_;
  const Vector6 q_ref_old = q_ref_;
  v_mean_ = v_ref_;
  qd_mean_ = qd_ref_;
  if (emergency_stop_ || protective_stop_ || power_ != Power::kRunning) {
    const double a = emergency_stop_ ? config_.emergency_stop_deceleration
                                     : config_.protective_stop_deceleration;
    decelerateJoints(a, dt);
    if (emergency_stop_ && qd_ref_.isZero(0.0) && qd_.cwiseAbs().maxCoeff() < 1e-6) {
      power_ = Power::kOff;
    }
  } else {
    if (control_.running) runControlProgram(dt);
    runProgram(dt);
    if (space_ == Space::kCartesian) {
      const Matrix6 J = kin_.jacobian(q_ref_);
      const bool moving = v_ref_.cwiseAbs().maxCoeff() > 0.0;
      const double cond = moving ? kin_.conditionNumber(q_ref_) : 0.0;
      if (moving && !(cond <= config_.singularity_condition_limit)) {
        std::ostringstream os;
        os << "cond(J) = " << cond << " > " << config_.singularity_condition_limit;
        protectiveStop(StopReason::kSingularity, os.str());
        qd_ref_ = qd_ref_old;
        decelerateJoints(config_.protective_stop_deceleration, dt);
      } else {
        qd_ref_ = J.partialPivLu().solve(v_ref_);
      }
    }
    const auto& spec = kin_.spec();
    for (int i = 0; i < 6 && !protective_stop_; ++i) {
      const double lim = spec.max_joint_speed[static_cast<std::size_t>(i)];
      if (!(std::fabs(qd_ref_(i)) <= lim)) {
        std::ostringstream os;
        os << "joint " << i << " at " << qd_ref_(i) << " rad/s, limit " << lim;
        protectiveStop(StopReason::kJointSpeedLimit, os.str());
        qd_ref_ = qd_ref_old;
        decelerateJoints(config_.protective_stop_deceleration, dt);
      }
    }
  }

  // 3. Integrate the target with the step's mean rate. In Cartesian programs the joint target is
  //    pulled onto the integrated Cartesian reference with one Newton step, so it does not drift.
  const bool cartesian = space_ == Space::kCartesian && !protective_stop_ && !emergency_stop_;
  if (cartesian) {
    q_ref_ = q_ref_old + 0.5 * (qd_ref_old + qd_ref_) * dt;
    x_ref_.translation() += v_mean_.head<3>() * dt;
    x_ref_.linear() = kin::expSo3(v_mean_.tail<3>() * dt) * x_ref_.linear();
    const Eigen::Isometry3d x = kin_.forward(q_ref_);
    Vector6 err;
    err.head<3>() = x_ref_.translation() - x.translation();
    err.tail<3>() = kin::logSo3(x_ref_.linear() * x.linear().transpose());
    q_ref_ += kin_.jacobian(q_ref_).partialPivLu().solve(err);
    // The commanded joint rates at the corrected pose, so J(q_target) qd_target is the twist.
    qd_ref_ = kin_.jacobian(q_ref_).partialPivLu().solve(v_ref_);
  } else {
    q_ref_ = q_ref_old + qd_mean_ * dt;
  }
  for (int i = 0; i < 6 && !protective_stop_ && !emergency_stop_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (q_ref_(i) < kin_.spec().q_min[k] || q_ref_(i) > kin_.spec().q_max[k]) {
      protectiveStop(StopReason::kJointPositionLimit, "joint " + std::to_string(i));
    }
  }

  // 4. The servo: joint positions follow the target through a first-order lag.
  last_step_.t0 = time_;
  last_step_.dt = dt;
  last_step_.tau = config_.servo_time_constant_s;
  last_step_.q0 = q_;
  last_step_.qd0 = qd_;
  last_step_.q_target0 = q_ref_old;
  last_step_.q_target1 = q_ref_;
  last_step_.qd_target1 = qd_ref_;
  for (int i = 0; i < 6; ++i) {
    double qd = 0.0;
    q_(i) =
        lagStep(q_(i), q_ref_old(i), q_ref_(i), qd_ref_(i), dt, config_.servo_time_constant_s, qd);
    qd_(i) = qd;
  }
  time_ += dt;
  ++cycles_;
  updateState();
}

void UrController::run(double seconds) {
  const auto n = static_cast<std::uint64_t>(std::llround(seconds / config_.period_s));
  for (std::uint64_t i = 0; i < n; ++i) step();
}

void UrController::updateState() {
  ur::RobotState s{};
  s.version = config_.version;
  s.time_s = time_;
  s.q_actual = toArr(q_);
  s.qd_actual = toArr(qd_);
  s.q_target = toArr(q_ref_);
  s.qd_target = toArr(qd_ref_);
  s.tcp_pose = toToolVector(kin_.forward(q_));
  s.tcp_speed = toArr(kin_.jacobian(q_) * qd_);
  s.tcp_pose_target = toToolVector(kin_.forward(q_ref_));
  s.tcp_speed_target = toArr(kin_.jacobian(q_ref_) * qd_ref_);
  s.motor_temperatures = {30.0, 31.0, 31.0, 29.0, 29.0, 29.0};
  s.speed_scaling = 1.0;
  const bool pre3 = ur::isPre3(config_.version);
  int jm = ur::joint_mode::kRunning;
  if (power_ == Power::kOff) {
    jm = (pre3 && emergency_stop_) ? ur::joint_mode::kEmergencyStopped : ur::joint_mode::kPowerOff;
  } else if (power_ == Power::kIdle) {
    jm = ur::joint_mode::kIdle;
  }
  s.joint_modes = {jm, jm, jm, jm, jm, jm};
  if (pre3) {
    if (emergency_stop_) {
      s.robot_mode = ur::robot_mode::kCb2EmergencyStopped;
    } else if (protective_stop_) {
      s.robot_mode = ur::robot_mode::kCb2SecurityStopped;
    } else if (power_ == Power::kOff) {
      s.robot_mode = ur::robot_mode::kCb2NoPower;
    } else {
      s.robot_mode = ur::robot_mode::kCb2Running;
    }
  } else {
    s.robot_mode = power_ == Power::kRunning ? ur::robot_mode::kRunning
                   : power_ == Power::kIdle  ? ur::robot_mode::kIdle
                                             : ur::robot_mode::kPowerOff;
  }
  s.safety_mode = emergency_stop_    ? ur::safety_mode::kRobotEmergencyStop
                  : protective_stop_ ? ur::safety_mode::kProtectiveStop
                                     : ur::safety_mode::kNormal;
  s.safety_status = s.safety_mode;
  s.program_state = program_ == Program::kNone ? 1 : 2;  // unverified numbering (reference 1.6)
  s.runtime_state = runtimeState();
  const ur::RtLayout& l = ur::rtLayout(config_.version);
  s.has_tcp_target = l.tcp_pose_target >= 0;
  s.has_robot_mode = l.robot_mode >= 0;
  s.has_joint_modes = l.joint_modes >= 0;
  s.has_safety_mode = l.safety_mode >= 0;
  s.has_speed_scaling = l.speed_scaling >= 0;
  s.has_program_state = l.program_state >= 0;
  s.has_safety_status = l.safety_status >= 0;
  state_ = s;
}

std::size_t UrController::packet(std::uint8_t* out, std::size_t capacity) const noexcept {
  return ur::encodeRtPacket(state_, config_.version, out, capacity);
}

std::string UrController::dashboard(std::string_view raw) {
  std::string_view line = raw;
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.remove_suffix(1);
  while (!line.empty() && line.front() == ' ') line.remove_prefix(1);
  if (line == "PolyscopeVersion") {
    const std::string_view v = ur::rtVersionName(config_.version);
    return "URSoftware " + std::string(v) + ".0.0 (petmoco-ursim)";
  }
  if (line == "robotmode") {
    const char* m = power_ == Power::kRunning ? "RUNNING"
                    : power_ == Power::kIdle  ? "IDLE"
                                              : "POWER_OFF";
    return std::string("Robotmode: ") + m;
  }
  if (line == "safetymode" || line == "safetystatus") {
    const char* m = emergency_stop_    ? "ROBOT_EMERGENCY_STOP"
                    : protective_stop_ ? "PROTECTIVE_STOP"
                                       : "NORMAL";
    return std::string(line == "safetymode" ? "Safetymode: " : "Safetystatus: ") + m;
  }
  if (line == "unlock protective stop") {
    if (unlockProtectiveStop()) return "Protective stop releasing";
    return "Cannot unlock protective stop until 5s after occurrence. Always inspect cause of "
           "protective stop before unlocking";
  }
  if (line == "close popup") return "closing popup";
  if (line == "power on") {
    powerOn();
    return "Powering on";
  }
  if (line == "brake release") {
    brakeRelease();
    return "Brake releasing";
  }
  if (line == "power off") {
    powerOff();
    return "Powering off";
  }
  if (line == "stop") {
    abortProgram();
    return "Stopped";
  }
  if (line == "programState") return program_ == Program::kNone ? "STOPPED" : "PLAYING";
  if (line == "quit") return "Disconnected";
  std::string shown(line.substr(0, kShownLineBytes));
  if (line.size() > kShownLineBytes) shown += "...";
  logLine("dashboard: could not understand '" + shown + "'");
  return "could not understand: '" + shown + "'";
}

}  // namespace petmoco::ursim
