// SPDX-License-Identifier: MIT
// UrController: a UR controller on a simulated clock (125 Hz), speedl/stopl/speedj/stopj, safety.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "petmoco/ur/rt_packet.hpp"
#include "petmoco/ursim/rtde_registers.hpp"
#include "petmoco/ursim/script.hpp"
#include "petmoco/ursim/ur_robot.hpp"

namespace petmoco::ursim {

/// Defaults reproduce the paper's ramp test (80 mm/s to 200 mm, ~16 ms mean lag): see docs/ur.md.
struct ControllerConfig {
  RobotModel robot = RobotModel::kUr5;
  ur::RtVersion version = ur::RtVersion::kV3_14;  ///< A 3.x CB3 (3.14/3.15: 1140-byte packets).
  double period_s = 0.008;                        ///< 125 Hz.
  /// Command-to-motion latency: a line received at controller time t takes effect in the first
  /// cycle that starts at or after t + latency. 0 = the next cycle.
  double command_latency_s = 0.0;
  /// First-order lag of the joint velocities behind the commanded ones.
  double servo_time_constant_s = 0.004;
  /// Deceleration when a speedl ends (its t runs out); 0 = the speedl's own acceleration.
  double program_end_deceleration = 0.0;
  /// Protective stop when cond(J) exceeds this while moving in Cartesian space.
  double singularity_condition_limit = 150.0;
  /// Joint deceleration of a protective stop (category 2) and an e-stop (category 1), rad/s^2.
  double protective_stop_deceleration = 15.0;
  double emergency_stop_deceleration = 15.0;
  /// The controller refuses "unlock protective stop" earlier than this after the stop.
  double unlock_delay_s = 5.0;
  /// Initial joint positions; NaN in q_initial[0] = the model's home pose.
  std::array<double, 6> q_initial{std::numeric_limits<double>::quiet_NaN(), 0, 0, 0, 0, 0};
  /// The TCP in the flange frame (the installation's TCP configuration, as set_tcp takes it:
  /// x, y, z in m and a rotation vector). Poses, speeds and speedl refer to this point.
  std::array<double, 6> tcp{0, 0, 0, 0, 0, 0};
};

/// The servo's motion over one controller cycle, in closed form: the target joints move linearly
/// from q_target0 to q_target1 during [t0, t0 + dt], and the actual joints follow through the
/// first-order lag from q0 (the model of ControllerConfig::servo_time_constant_s).
struct ServoStep {
  double t0 = 0.0;
  double dt = 0.0;
  double tau = 0.0;
  Vector6 q0 = Vector6::Zero();   ///< actual joints at t0
  Vector6 qd0 = Vector6::Zero();  ///< actual joint velocities at t0
  Vector6 q_target0 = Vector6::Zero();
  Vector6 q_target1 = Vector6::Zero();
  Vector6 qd_target1 = Vector6::Zero();
  /// Actual joint positions and velocities at time t in [t0, t0 + dt].
  void at(double t, Vector6& q, Vector6& qd) const noexcept;
};

/// Why the robot stopped.
enum class StopReason : std::uint8_t {
  kNone,
  kJointSpeedLimit,
  kJointPositionLimit,
  kSingularity,
  kInjectedProtectiveStop,
  kEmergencyStop
};
std::string_view stopReasonName(StopReason reason) noexcept;

/// The controller model. Not thread-safe: the server and the co-simulation each own one and call
/// it from one thread.
class UrController {
 public:
  explicit UrController(ControllerConfig config = {});

  /// Queues one script line received at the current controller time (see command_latency_s).
  /// A program "def name():" ... "end" arrives as several lines and is queued whole at its "end";
  /// the only program the simulator runs is petmoco's RTDE control program (rtde_program.hpp).
  void submitScript(std::string_view line);
  /// Queues one line received at controller time `arrival_s`, which may lie inside the cycle that
  /// just ended (a lock-step co-simulation steps the controller ahead of the commands that cannot
  /// affect that cycle): it takes effect in the first cycle starting after arrival + latency.
  void submitScript(std::string_view line, double arrival_s);
  /// Queues RTDE input-register writes received at controller time `arrival_s` (NaN: now); they
  /// take effect like a line received then (the first cycle starting after arrival + latency).
  void submitRegisterWrites(const RegisterWrite* writes, std::size_t n, double arrival_s);
  /// Counts and logs a line the transport refused (too long, ...) as a rejected script.
  void rejectLine(std::string_view line, std::string_view why) { reject(line, why); }
  /// Advances one period: applies due lines, runs the program, integrates.
  void step();
  /// Steps until time() has advanced by `seconds` (rounded to whole periods).
  void run(double seconds);

  /// The state the next packet reports (the one after the last step()).
  const ur::RobotState& state() const noexcept { return state_; }
  /// Encodes state() in the configured version. Returns bytes written (0: no room).
  std::size_t packet(std::uint8_t* out, std::size_t capacity) const noexcept;
  std::uint64_t cycles() const noexcept { return cycles_; }
  double time() const noexcept { return time_; }
  /// The servo motion of the cycle that ended at time() (zero-length before the first step).
  const ServoStep& lastStep() const noexcept { return last_step_; }

  /// Answers one dashboard (port 29999) command line (without the '\n').
  std::string dashboard(std::string_view line);

  void injectProtectiveStop();
  /// Pendant e-stop pressed: category-1 stop, then power off; safety_mode 7.
  void injectEmergencyStop();
  /// E-stop released: safety mode normal, robot powered off (power on, brake release to run).
  void releaseEmergencyStop();
  /// As the dashboard's "unlock protective stop"; false if too early or not stopped.
  bool unlockProtectiveStop();
  void powerOn();
  void brakeRelease();
  void powerOff();

  bool protectiveStopped() const noexcept { return protective_stop_; }
  bool emergencyStopped() const noexcept { return emergency_stop_; }
  StopReason lastStopReason() const noexcept { return stop_reason_; }
  std::uint64_t scriptsAccepted() const noexcept { return accepted_; }
  std::uint64_t scriptsRejected() const noexcept { return rejected_; }
  /// Every rejection and safety event, as logged (oldest first, last 256 kept).
  const std::deque<std::string>& log() const noexcept { return log_; }
  /// Also send log lines here (e.g. stderr in the tool), at most kSinkLinesPerSecond per second
  /// of controller time; the lines held back are counted in one "suppressed" line.
  void setLogSink(std::function<void(std::string_view)> sink) { sink_ = std::move(sink); }
  static constexpr int kSinkLinesPerSecond = 20;
  /// Longest part of a rejected line that a log line shows.
  static constexpr std::size_t kShownLineBytes = 120;

  /// The registers RTDE and the control program share.
  const RtdeRegisters& registers() const noexcept { return registers_; }
  /// The RTDE control program (running while it executes, stopped by a new program, a stop, its
  /// watchdog or invalid register values).
  const ControlProgramState& controlProgram() const noexcept { return control_; }
  const RtdeWatchdog& watchdog() const noexcept { return watchdog_; }
  /// runtime_state as RTDE reports it (2 playing while a program runs, else 1 stopped).
  int runtimeState() const noexcept;

  const UrKinematics& kinematics() const noexcept { return kin_; }
  const ControllerConfig& config() const noexcept { return config_; }

 private:
  enum class Program : std::uint8_t { kNone, kSpeedL, kStopL, kSpeedJ, kStopJ, kMoveJ };
  enum class Space : std::uint8_t { kCartesian, kJoint };
  enum class Power : std::uint8_t { kOff, kIdle, kRunning };

  void execute(const ScriptCommand& cmd, std::string_view line);
  void startMotion(const ScriptCommand& cmd);
  // The RTDE control program and registers (resident_program.cpp).
  bool collectProgramLine(std::string_view line, double arrival_s);
  void startProgram(const std::string& text);
  void applyRegisterWrites();
  void runControlProgram(double dt);
  void stopControlProgram(const char* why);
  void reject(std::string_view line, std::string_view why);
  void logLine(std::string message);
  void protectiveStop(StopReason reason, const std::string& detail);
  void abortProgram() noexcept;
  void runProgram(double dt);
  void rampCartesian(const Vector6& target, double a_lin, double a_rot, double dt) noexcept;
  void rampJoint(const Vector6& target, double a, double dt) noexcept;
  void decelerateJoints(double a, double dt) noexcept;
  void updateState();
  bool startMoveJ(const ScriptCommand& cmd, std::string_view line);
  void runMoveJ(double dt) noexcept;

  ControllerConfig config_;
  UrKinematics kin_;
  double time_ = 0.0;
  std::uint64_t cycles_ = 0;

  struct Pending {
    double due;
    std::string line;
  };
  std::deque<Pending> pending_;
  struct PendingWrites {
    double due;
    std::vector<RegisterWrite> writes;
  };
  std::deque<PendingWrites> pending_writes_;
  std::string program_text_;  // a def ... end program being received
  bool collecting_program_ = false;
  RtdeRegisters registers_;
  RtdeWatchdog watchdog_;
  ControlProgramState control_;

  Program program_ = Program::kNone;
  Space space_ = Space::kJoint;
  Vector6 target_ = Vector6::Zero();
  double a_lin_ = 1.0;
  double a_rot_ = 1.0;
  double t_end_ = std::numeric_limits<double>::infinity();
  bool returns_at_speed_ = false;
  // movej: q(t) = move_q0_ + move_dq_ * s(t - move_start_) / move_d_, s a trapezoid (v, a).
  Vector6 move_q0_ = Vector6::Zero();
  Vector6 move_dq_ = Vector6::Zero();
  double move_d_ = 0.0;
  double move_v_ = 0.0;
  double move_a_ = 0.0;
  double move_ta_ = 0.0;
  double move_T_ = 0.0;
  double move_start_ = 0.0;

  Vector6 q_;                          // actual joint positions
  Vector6 qd_;                         // actual joint velocities (servo output)
  Vector6 q_ref_;                      // target joint positions (integrated commanded velocity)
  Vector6 qd_ref_;                     // commanded joint velocities
  Vector6 v_ref_;                      // commanded TCP twist (Cartesian programs)
  Vector6 v_mean_ = Vector6::Zero();   // mean of v_ref_ over the current step
  Vector6 qd_mean_ = Vector6::Zero();  // mean of qd_ref_ over the current step
  Eigen::Isometry3d x_ref_ = Eigen::Isometry3d::Identity();  // integrated Cartesian reference

  Power power_ = Power::kRunning;
  bool protective_stop_ = false;
  bool emergency_stop_ = false;
  double protective_stop_time_ = 0.0;
  StopReason stop_reason_ = StopReason::kNone;
  std::uint64_t accepted_ = 0;
  std::uint64_t rejected_ = 0;
  std::deque<std::string> log_;
  std::function<void(std::string_view)> sink_;
  double sink_window_start_ = 0.0;  // controller time the current one-second window began
  int sink_lines_in_window_ = 0;
  std::uint64_t sink_suppressed_ = 0;
  ur::RobotState state_{};
  ServoStep last_step_;
};

}  // namespace petmoco::ursim
