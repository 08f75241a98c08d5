// SPDX-License-Identifier: MIT
// The lab in one process: the whole system in lock step on simulated time, every layer real.
//
//   head trajectory -> HeadReplayController -> UrRobotIo -> InProcessConnection -> URScript ->
//   UR3 (ursim UrController) -> helmet pose;  UR5 (ursim) -> ring pose;
//   strings = IK(T_ring_helmet) -> plant::StringLines (60 counts/mm, drum index) -> A/B/I lines ->
//   firmware (cosim::BoardStepper: the reference model or the Verilated RTL) -> Ethernet frames ->
//   CoreDatagramHandler -> net::InProcessTransport -> board::Board::readFeedback ->
//   BoardMeasurementSource -> EncoderInterface (1 kHz) -> LatestValue -> Ur5Loop (125 Hz, paced
//   by the UR5's packets) -> UrRobotIo -> URScript -> UR5.
// Or, with RobotInterface::kRtde, the UR5 side is ur::RtdeClient <-> ursim::RtdeSession (RTDE
// packages through both codecs) and the register-driven control program, at the controller's
// rate (500 Hz on an e-Series): Ur5Loop -> UrRobotIo -> RtdeClient -> input registers -> UR5.
//
// The host side is the library a real deployment links; only the transports are in-process.
// docs/experiments.md ("The lab") describes the scene, the schedule and why it is causal.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include "petmoco/app/adapters.hpp"
#include "petmoco/app/encoder_interface.hpp"
#include "petmoco/app/head_replay_loop.hpp"
#include "petmoco/app/ur5_loop.hpp"
#include "petmoco/board/board.hpp"
#include "petmoco/control/head_replay.hpp"
#include "petmoco/cosim/board_stepper.hpp"
#include "petmoco/cosim/core_transport.hpp"
#include "petmoco/kin/string_platform.hpp"
#include "petmoco/motion/trajectory.hpp"
#include "petmoco/net/transport.hpp"
#include "petmoco/plant/string_lines.hpp"
#include "petmoco/rt/clock.hpp"
#include "petmoco/rt/latest_value.hpp"
#include "petmoco/ur/rtde_client.hpp"
#include "petmoco/ursim/controller.hpp"
#include "petmoco/ursim/in_process.hpp"
#include "petmoco/ursim/rtde_in_process.hpp"

namespace petmoco::cosim {

/// How the host's UR5 loop talks to the UR5.
enum class RobotInterface : std::uint8_t {
  /// The real-time interface (port 30003): a state packet every 8 ms, speedl/stopl as URScript
  /// lines (the paper's CB3 path).
  kRealTime,
  /// RTDE (port 30004, protocol 2): data packages at the controller's rate and the commands in
  /// the input registers of petmoco's control program (ur/rtde_program.hpp).
  kRtde
};
const char* robotInterfaceName(RobotInterface which) noexcept;
/// "rt" or "rtde"; false for anything else (`out` unchanged).
bool parseRobotInterface(const std::string& text, RobotInterface& out) noexcept;

/// Where the robots stand and how the ring and helmet sit on them. The world frame is the UR5's
/// base frame. At the start both robots are at rest and the helmet frame {H} coincides with the
/// ring frame {R} (the string platform's nominal pose): z up, x anterior (the walking direction
/// of the trajectory) at `heading_rad` about z from the UR5's x axis, y to the subject's left.
/// The default stands the UR5 at the subject's right, reaching over the head: then head pitch (the
/// largest slow rotation of walking) swings the ring's lever across the UR5's reach instead of
/// along it.
struct Scene {
  double heading_rad = -1.5708;
  /// UR5 joints at the start (rad): the CB3 home pose, flange pointing down.
  std::array<double, 6> ur5_q{0.0, -1.5708, 1.5708, -1.5708, -1.5708, 0.0};
  /// UR3 joints at the start (rad): the home pose with the wrist turned so the flange points
  /// horizontally at the back of the head.
  std::array<double, 6> ur3_q{0.0, -1.5708, 1.5708, -3.14159, -1.5708, 0.0};
  /// Distance from the UR5 flange to the ring centre along the flange's z axis (m).
  double ring_offset_m = 0.20;
  /// Distance from the UR3 flange to the helmet centre along the flange's z axis (m).
  double helmet_offset_m = 0.12;
};

/// What a Scene works out to: each robot's TCP configuration (ring / helmet frame in the flange
/// frame, as UR's set_tcp takes it) and the UR3's base in the world.
struct SceneFrames {
  std::array<double, 6> ur5_tcp{};
  std::array<double, 6> ur3_tcp{};
  Eigen::Isometry3d T_world_ur3 = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_world_ring0 = Eigen::Isometry3d::Identity();  ///< ring (= helmet) at start
  Eigen::Isometry3d T_ur3_helmet0 = Eigen::Isometry3d::Identity();  ///< helmet at start, UR3 base
};
SceneFrames solveScene(const Scene& scene);

/// Settings of one lab run. Defaults: the paper's system and plant (docs/experiments.md).
struct LabConfig {
  /// The motion the UR3 reproduces through the head-replay controller (x, y, z in mm and roll,
  /// pitch, yaw in deg relative to the start, in the helmet's start frame). Its rate is the
  /// replay controller's step (the paper: 60 Hz). Must not be empty.
  motion::Trajectory head;
  /// The string geometry the host computes with (the encoder interface's forward kinematics).
  kin::StringPlatform platform = kin::StringPlatform::proposedGeometry();
  /// The plant's true string geometry when it differs from `platform` (a geometry error,
  /// docs/imaging.md); unset: the plant has `platform`.
  std::optional<kin::StringPlatform> plant_platform;
  /// The geometry the plant's strings follow.
  const kin::StringPlatform& plantPlatform() const noexcept {
    return plant_platform ? *plant_platform : platform;
  }
  Firmware firmware = Firmware::kModel;
  /// Seeds the RTL's power-up state, the phases of the robots' and the replay's clocks against
  /// the encoder reads, and each string's drum angle. Same seed, same run.
  std::uint32_t seed = 1;
  /// False: the UR5 loop still runs and logs, but its commands are not sent (the UR5 holds still:
  /// the paper's sine test, where "the other components were inactive").
  bool compensate = true;
  app::EncoderInterfaceConfig encoder;
  app::Ur5LoopConfig ur5;
  control::HeadReplayConfig replay;  ///< period_s is set from the trajectory's rate
  app::HeadReplayLoopConfig replay_loop;
  /// The two controllers (robot model, version, latency, servo lag). q_initial and tcp are set
  /// from the scene.
  ursim::ControllerConfig ur3_robot{};
  ursim::ControllerConfig ur5_robot{};
  /// How the UR5 loop reaches the UR5. kRtde: the UR5 loop runs once per RTDE data package, at
  /// the rate of ur5_robot.period_s (useRtde() sets the e-Series' 500 Hz).
  RobotInterface ur5_interface = RobotInterface::kRealTime;
  /// kRtde: the control program's watchdog on its sequence register (no command for
  /// 1 / rtde_watchdog_hz stops the program, and with it the robot).
  double rtde_watchdog_hz = 50.0;
  Scene scene;
  plant::StringEncoderConfig encoder_hw{};  ///< 60 counts/mm, 50 mm drum; zero set per string
  /// Period of the plant's knots (the strings are cubic Hermite curves between them), cycles.
  std::uint64_t knot_cycles = 49152;
  /// Preload channels 1-6 to 0 after discovery (the helmet is at nominal), as on hardware.
  bool preload_zero = true;
  /// The Ethernet link between host and board (bit/s; 0: frames take no time). The FPGA1394
  /// V2's KSZ8851 is 100 Mb/s: a read's request reaches the board its wire time after it was
  /// sent, and the host stamps the sample when the reply's last bit is in (docs/experiments.md,
  /// "Measurement latency").
  double board_link_bits_per_s = 100e6;
};

/// Switches `config` to RTDE on an e-Series UR5 at `period_s` (0.002: 500 Hz): the UR5
/// controller's period and version (5.10), the UR5 loop's nominal period (which the predictive
/// compensator's robot model takes), and the plausibility monitor's cycle counts scaled so they
/// hold the same times as at 125 Hz (follow: 25 -> 100 cycles = 200 ms; head motion: 3 -> 12 =
/// 24 ms). The UR3 keeps the real-time interface. Call it once, on a 125 Hz configuration.
void useRtde(LabConfig& config, double period_s = 0.002);

/// One 1 kHz encoder cycle, with the truth at the sample's time stamp (the plant's exact relative
/// pose when the host has the sample: the reply's arrival).
struct EncoderRecord {
  std::int64_t t_ns = 0;  ///< the sample's time stamp (the reply's arrival at the host)
  bool read_ok = false;
  const control::EncoderSample* sample = nullptr;
  const control::HeadMeasurement* measurement = nullptr;
  const board::Feedback* feedback = nullptr;
  kin::Pose truth;                                    ///< T_ring_helmet (mm)
  kin::Vector6 truth_twist = kin::Vector6::Zero();    ///< [mm/s; rad/s] in {R}
  kin::Vector6 truth_lengths = kin::Vector6::Zero();  ///< string lengths (mm)
};

/// One UR5 packet and what the loop did with it.
struct Ur5Record {
  std::int64_t t_ns = 0;
  const ur::RobotState* state = nullptr;  ///< the packet as decoded by the client
  const app::Ur5Cycle* cycle = nullptr;
  bool sent = false;  ///< the command went to the robot (false with compensate = false)
};

/// One UR3 packet (the helmet as the UR3 reports it, 125 Hz).
struct Ur3Record {
  std::int64_t t_ns = 0;
  const ur::RobotState* state = nullptr;
};

/// Receives the lab's records as they happen (all pointers valid during the call only).
class LabObserver {
 public:
  virtual ~LabObserver() = default;
  virtual void onEncoder(const EncoderRecord&) {}
  virtual void onUr5(const Ur5Record&) {}
  virtual void onReplay(const app::HeadReplayStep&) {}
  virtual void onUr3(const Ur3Record&) {}
  /// After every simulated millisecond (progress reports; returning false stops the run).
  virtual bool onMillisecond(std::int64_t /*t_ns*/) { return true; }
  /// Rows of the run's log that could not be written so far. Any loss latches the stop kLogFailed
  /// in the UR5 loop at its next cycle (and again after a clear), as petmoco-track does on
  /// hardware: a run is never recorded with holes.
  virtual std::uint64_t rowsLost() const { return 0; }
};

/// Counters of a run.
struct LabStats {
  std::uint64_t encoder_cycles = 0, read_failures = 0, ur5_cycles = 0, replay_steps = 0;
  std::uint64_t board_cycles = 0;
  /// Of the 8 x board_cycles channel-cycles, those evaluated edge by edge (model firmware only).
  std::uint64_t board_channel_cycles_evaluated = 0;
  std::uint64_t string_edges = 0;
  std::uint64_t lines_past_horizon = 0;  ///< must stay 0: the schedule is causal (tests)
  std::uint64_t wedged = 0;
  double simulated_s = 0.0;
  double wall_s = 0.0;
};

class Lab {
 public:
  /// Builds the plant, the firmware and the host side, and runs the board discovery.
  /// @throws ConfigError (bad trajectory, firmware not in the build), and what board discovery
  ///         throws.
  explicit Lab(LabConfig config);
  ~Lab();
  Lab(const Lab&) = delete;
  Lab& operator=(const Lab&) = delete;

  /// Runs until `duration_s` of simulated time, `stop` or an observer says stop. May be called
  /// again to continue.
  void run(double duration_s, LabObserver* observer = nullptr,
           const std::atomic<bool>* stop = nullptr);
  /// Latches an operator stop in the UR5 loop (the next UR5 cycle commands stopl).
  void requestStop();

  double now_s() const noexcept;
  const LabStats& stats() const noexcept { return stats_; }
  const LabConfig& config() const noexcept { return config_; }
  const SceneFrames& frames() const noexcept { return frames_; }
  const app::Ur5Loop& ur5Loop() const noexcept { return *ur5_loop_; }
  const app::EncoderInterface& encoderInterface() const noexcept { return *encoder_; }
  const board::Board& board() const noexcept { return *board_; }
  const ursim::UrController& ur3() const noexcept { return ur3_.controller; }
  const ursim::UrController& ur5() const noexcept { return ur5_.controller; }
  /// The UR5's RTDE client (kRtde; nullptr with the real-time interface).
  const ur::RtdeClient* ur5Rtde() const noexcept { return ur5_.rtde.get(); }
  /// The UR5's RTDE session in the simulator (kRtde; nullptr otherwise).
  const ursim::RtdeSession* ur5RtdeSession() const noexcept {
    return ur5_.rtde_stream ? &ur5_.rtde_stream->session() : nullptr;
  }
  /// The plant's exact helmet pose in the ring frame at a time the robots' motion is known for.
  kin::Pose truthAt(std::int64_t t_ns) const;

 private:
  /// A simulated robot with its in-process link (real-time or RTDE) and its motion history.
  struct Robot {
    /// `rtde_watchdog_hz` > 0: the RTDE link (client set up, control program started).
    Robot(const ursim::ControllerConfig& c, std::uint64_t phase_cycles,
          double rtde_watchdog_hz = 0.0);
    ursim::UrController controller;
    ursim::InProcessConnection link;  // the real-time interface
    std::unique_ptr<ursim::InProcessRtdeStream> rtde_stream;
    std::unique_ptr<ur::RtdeClient> rtde;
    std::uint64_t period = 0;  ///< lab cycles per controller cycle
    std::uint64_t phase = 0;   ///< lab cycle of packet 0
    /// Controller cycles and time at packet 0 (0, except after the RTDE program's start-up).
    std::uint64_t cycle0 = 0;
    double time0 = 0.0;
    /// Controller time at lab cycle `c`.
    double controllerTime(double c) const;
    /// The client the host's loop uses (RtdeClient or the real-time link).
    ur::RobotConnection& connection() noexcept;
    /// Controller time of the commands that follow.
    void setArrivalTime(double controller_time_s) noexcept;
    /// Encodes the state after the last step as this link's packet (real-time or RTDE).
    std::vector<std::uint8_t> capture();
    struct Step {
      std::uint64_t start = 0, end = 0;  ///< lab cycles
      ursim::ServoStep servo;
    };
    std::deque<Step> steps;                         ///< stepped motion still needed, oldest first
    std::deque<std::vector<std::uint8_t>> packets;  ///< encoded, not yet delivered
    std::uint64_t known = 0;                        ///< lab cycle up to which the motion is known
    std::uint64_t next_packet = 0;                  ///< index of the next packet to deliver
    std::uint64_t packetCycle(std::uint64_t j) const;
    /// Delivers the next packet (at its cycle) to the link.
    void deliverNext();
    /// Forgets the motion before lab cycle `c`.
    void trim(std::uint64_t c);
    /// Steps the controller once more (the motion up to `known` + 8 ms becomes known).
    void stepAhead();
    /// Position/orientation (m) and twist [m/s; rad/s] of the TCP at lab cycle `c` (known).
    void tcpAt(double c, Eigen::Isometry3d& T, kin::Vector6& twist) const;
  };

  void extendPlant(std::uint64_t cycle);
  void advanceUr3To(std::uint64_t cycle);
  void relativeAt(double cycle, kin::Pose& T_ring_helmet, kin::Vector6& twist) const;
  void encoderEvent(std::uint64_t cycle, LabObserver* observer);
  void ur5Event(std::uint64_t cycle, LabObserver* observer);
  void replayEvent(std::uint64_t cycle, LabObserver* observer);
  void setClock(std::uint64_t cycle);

  LabConfig config_;
  SceneFrames frames_;
  std::unique_ptr<plant::StringLines> lines_;
  std::unique_ptr<BoardStepper> stepper_;
  std::unique_ptr<CoreDatagramHandler> handler_;
  std::unique_ptr<net::InProcessTransport> transport_;
  std::unique_ptr<board::Board> board_;
  rt::SimulatedClock clock_;
  std::unique_ptr<app::BoardMeasurementSource> board_source_;
  std::unique_ptr<control::MeasurementSource> source_;  // board_source_, remembering the sample
  control::EncoderSample sample_;
  std::unique_ptr<app::EncoderInterface> encoder_;
  rt::LatestValue<control::HeadMeasurement> box_;
  std::unique_ptr<app::Ur5Loop> ur5_loop_;
  Robot ur3_;
  Robot ur5_;
  std::unique_ptr<app::UrRobotIo> ur5_io_;
  std::unique_ptr<control::RobotIo> ur5_gate_;  // drops the sends when compensate is false
  rt::SimulatedClock ur3_clock_;                // the UR3 side runs ahead on its own clock
  std::unique_ptr<app::UrRobotIo> ur3_io_;
  std::unique_ptr<control::HeadReplayController> replay_;
  std::unique_ptr<app::HeadReplayLoop> replay_loop_;
  std::uint64_t replay_phase_ = 0;
  double replay_period_cycles_ = 0.0;  ///< board cycles per trajectory sample (its own rate)
  std::uint64_t next_replay_ = 0;      ///< index of the next replay step
  std::uint64_t next_read_ = 1;        ///< index of the next encoder read (at k ms)
  std::uint64_t next_ur5_ = 0;
  std::array<double, plant::kNumChannels> idle_lengths_{};
  LabStats stats_;
  bool stop_requested_ = false;
  LabObserver* ur3_observer_ = nullptr;  // the UR3 side's records (it runs ahead)
};

}  // namespace petmoco::cosim
