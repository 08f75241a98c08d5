// SPDX-License-Identifier: MIT
// The lab in one process: scene, plant, firmware, host loops and the lock-step schedule.
#include "petmoco/cosim/lab.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <string>

#include "petmoco/cosim/model_board.hpp"
#include "petmoco/error.hpp"
#include "petmoco/kin/pose.hpp"
#include "petmoco/ur/command.hpp"
#include "petmoco/ur/rtde_program.hpp"
#include "petmoco/ur/rtde_protocol.hpp"

namespace petmoco::cosim {
namespace {

constexpr std::uint64_t kCyclesPerMs = 49152;      // 49.152 MHz
constexpr std::uint64_t kUrPeriodCycles = 393216;  // 8 ms
constexpr std::uint32_t kBoardIp = 0x7F000001;     // 127.0.0.1 (what the IP assignment writes)
constexpr double kIdleLengthMm = 100.0;            // channels 7 and 8: no string, still

std::int64_t cyclesToNs(double c) {
  return static_cast<std::int64_t>(std::llround(c * (1e9 / kSysclkHz)));
}

Eigen::Isometry3d makeIso(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = p;
  return T;
}

ursim::Vector6 toVec6(const std::array<double, 6>& a) {
  return Eigen::Map<const ursim::Vector6>(a.data());
}

/// RobotIo that forwards states and drops (but accepts) commands: the UR5 holds still while the
/// loop runs (compensate = false).
class GatedRobotIo final : public control::RobotIo {
 public:
  GatedRobotIo(control::RobotIo& inner, bool pass) : inner_(inner), pass_(pass) {}
  bool waitForState(control::RobotState& out, std::int64_t timeout_ns) noexcept override {
    return inner_.waitForState(out, timeout_ns);
  }
  bool send(const control::RobotCommand& command) noexcept override {
    return pass_ ? inner_.send(command) : true;
  }

 private:
  control::RobotIo& inner_;
  bool pass_;
};

/// A MeasurementSource that keeps a copy of every sample it passes on (for the records).
class RecordingSource final : public control::MeasurementSource {
 public:
  RecordingSource(control::MeasurementSource& inner, control::EncoderSample& last)
      : inner_(inner), last_(last) {}
  bool read(control::EncoderSample& out) noexcept override {
    const bool ok = inner_.read(out);
    if (ok) last_ = out;
    return ok;
  }

 private:
  control::MeasurementSource& inner_;
  control::EncoderSample& last_;
};

}  // namespace

const char* robotInterfaceName(RobotInterface which) noexcept {
  return which == RobotInterface::kRtde ? "rtde" : "rt";
}

bool parseRobotInterface(const std::string& text, RobotInterface& out) noexcept {
  if (text == "rt") {
    out = RobotInterface::kRealTime;
    return true;
  }
  if (text == "rtde") {
    out = RobotInterface::kRtde;
    return true;
  }
  return false;
}

void useRtde(LabConfig& config, double period_s) {
  config.ur5_interface = RobotInterface::kRtde;
  config.ur5_robot.period_s = period_s;
  config.ur5_robot.version = ur::RtVersion::kV5_10;
  config.ur5.nominal_period_s = period_s;
  config.ur5.predictive.robot.period_s = period_s;
  // The plausibility monitor counts UR5 loop cycles: the same times at the faster rate.
  const double per_cycle = 0.008 / period_s;
  auto& p = config.ur5.plausibility;
  p.follow_cycles =
      static_cast<int>(std::lround(std::clamp(p.follow_cycles * per_cycle, 1.0, 1e6)));
  p.head_motion_cycles =
      static_cast<int>(std::lround(std::clamp(p.head_motion_cycles * per_cycle, 1.0, 1e6)));
}

SceneFrames solveScene(const Scene& scene) {
  SceneFrames f;
  // The ring: ring_offset along the UR5 flange's z axis, x at the heading, z up.
  const Eigen::Matrix3d R_w_ring =
      Eigen::AngleAxisd(scene.heading_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const ursim::UrKinematics ur5(ursim::robotSpec(ursim::RobotModel::kUr5));
  const Eigen::Isometry3d F5 = ur5.flange(toVec6(scene.ur5_q));
  const Eigen::Isometry3d tool5 =
      makeIso(F5.linear().transpose() * R_w_ring, Eigen::Vector3d(0.0, 0.0, scene.ring_offset_m));
  f.ur5_tcp = ursim::toToolVector(tool5);
  f.T_world_ring0 = F5 * tool5;
  // The helmet: helmet_offset along the UR3 flange's z axis. The UR3 base is turned about the
  // vertical so that this axis points anterior (world +x), and placed so that the helmet
  // coincides with the ring.
  const ursim::UrKinematics ur3(ursim::robotSpec(ursim::RobotModel::kUr3));
  const Eigen::Isometry3d F3 = ur3.flange(toVec6(scene.ur3_q));
  const Eigen::Vector3d z3 = F3.linear().col(2);
  const double yaw = scene.heading_rad - std::atan2(z3.y(), z3.x());  // flange axis -> anterior
  const Eigen::Matrix3d R_w3 = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d R_flange_helmet = F3.linear().transpose() * R_w3.transpose() * R_w_ring;
  const Eigen::Isometry3d tool3 =
      makeIso(R_flange_helmet, Eigen::Vector3d(0.0, 0.0, scene.helmet_offset_m));
  f.ur3_tcp = ursim::toToolVector(tool3);
  f.T_ur3_helmet0 = F3 * tool3;
  f.T_world_ur3 =
      makeIso(R_w3, f.T_world_ring0.translation() - R_w3 * f.T_ur3_helmet0.translation());
  return f;
}

// ---------------------------------------------------------------------------------------------
// Robot

namespace {
std::uint64_t periodCycles(double period_s) {
  const double c = period_s * kSysclkHz;
  if (!(c >= static_cast<double>(kCyclesPerMs)) || c > 8.0 * kUrPeriodCycles ||
      std::fabs(c - std::round(c)) > 1e-6) {
    throw ConfigError(
        "lab: a robot period must be 1..64 ms and a whole number of 49.152 MHz "
        "cycles (0.002 or 0.008 s)");
  }
  return static_cast<std::uint64_t>(std::llround(c));
}
}  // namespace

Lab::Robot::Robot(const ursim::ControllerConfig& c, std::uint64_t phase_cycles,
                  double rtde_watchdog_hz)
    : controller(c), link(controller), period(periodCycles(c.period_s)), phase(phase_cycles) {
  link.setManualDelivery(true);
  if (rtde_watchdog_hz > 0.0) {
    // As a deployment starts it: the RTDE set-up (protocol, version, recipes, start), then the
    // control program (sent as a script; it runs from the controller's next cycle).
    rtde_stream = std::make_unique<ursim::InProcessRtdeStream>(controller);
    rtde_stream->setManualDelivery(true);
    ur::RtdeClientConfig rc;
    rc.frequency_hz = 1.0 / c.period_s;
    rtde = std::make_unique<ur::RtdeClient>(*rtde_stream, rc);
    rtde->setup();
    ursim::submitProgram(controller, ur::rtde::formatControlScript(rtde_watchdog_hz, c.period_s));
    // A deployment waits for the program to play (runtime_state 2) before its loop starts: the
    // lab's clock starts at that cycle (the robot has not moved: no command yet).
    while (controller.runtimeState() != ur::rtde::runtime_state::kPlaying) {
      if (controller.cycles() > 8) throw Error("lab: the RTDE control program did not start");
      controller.step();
    }
    (void)rtde_stream->captureCycle();  // the packages of the start-up, never delivered
    cycle0 = controller.cycles();
    time0 = controller.time();
  }
  packets.push_back(capture());  // packet 0: the state at controller time 0
  known = phase;                 // at rest before its clock starts
}

ur::RobotConnection& Lab::Robot::connection() noexcept {
  if (rtde) return *rtde;
  return link;
}

void Lab::Robot::setArrivalTime(double controller_time_s) noexcept {
  if (rtde_stream) {
    rtde_stream->setArrivalTime(controller_time_s);
  } else {
    link.setArrivalTime(controller_time_s);
  }
}

std::vector<std::uint8_t> Lab::Robot::capture() {
  if (rtde_stream) return rtde_stream->captureCycle();
  std::vector<std::uint8_t> p(ur::kMaxRtPacketSize);
  p.resize(controller.packet(p.data(), p.size()));
  return p;
}

std::uint64_t Lab::Robot::packetCycle(std::uint64_t j) const { return phase + j * period; }

double Lab::Robot::controllerTime(double c) const {
  return time0 + (c - static_cast<double>(phase)) / kSysclkHz;
}

void Lab::Robot::stepAhead() {
  controller.step();
  Step s;
  s.end = packetCycle(controller.cycles() - cycle0);
  s.start = s.end - period;
  s.servo = controller.lastStep();
  steps.push_back(s);
  packets.push_back(capture());
  known = s.end;
}

void Lab::Robot::deliverNext() {
  if (packets.empty()) return;  // never: the schedule steps ahead of the deliveries
  if (rtde_stream) {
    rtde_stream->deliver(packets.front().data(), packets.front().size());
  } else {
    link.deliver(packets.front().data(), packets.front().size());
  }
  packets.pop_front();
  ++next_packet;
}

void Lab::Robot::trim(std::uint64_t c) {
  while (steps.size() > 1 && steps.front().end < c) steps.pop_front();
}

void Lab::Robot::tcpAt(double c, Eigen::Isometry3d& T, kin::Vector6& twist) const {
  ursim::Vector6 q = toVec6(controller.config().q_initial), qd = ursim::Vector6::Zero();
  if (c > static_cast<double>(phase) && !steps.empty()) {
    // The step holding c (the last one if c is past the known motion: callers do not do that).
    const Step* s = &steps.back();
    for (const Step& st : steps) {
      if (c <= static_cast<double>(st.end)) {
        s = &st;
        break;
      }
    }
    s->servo.at(controllerTime(c), q, qd);
  }
  const auto& kin = controller.kinematics();
  T = kin.forward(q);
  twist = kin.jacobian(q) * qd;
}

// ---------------------------------------------------------------------------------------------
// Lab

namespace {

ursim::ControllerConfig robotConfig(ursim::ControllerConfig c, ursim::RobotModel model,
                                    const std::array<double, 6>& q,
                                    const std::array<double, 6>& tcp) {
  c.robot = model;
  c.q_initial = q;
  c.tcp = tcp;
  return c;
}

std::uint64_t draw(std::mt19937& rng, std::uint64_t n) { return rng() % n; }

struct Phases {
  std::uint64_t ur5, ur3, replay;
  std::array<double, kin::kNumStrings> drum;
};

/// The replay's period in board cycles: the trajectory's own rate (a 60 Hz capture: 819200).
double replayPeriodCycles(double rate_hz) { return kSysclkHz / rate_hz; }

Phases drawPhases(std::uint32_t seed) {
  std::mt19937 rng(seed);
  Phases p{};
  // UR5 packets: never within 50 us of an encoder read (the reads are at whole milliseconds), so
  // a read's exchange is always over before the UR5 loop looks at the measurement.
  p.ur5 = kCyclesPerMs * (1 + draw(rng, 8)) + 2458 + draw(rng, kCyclesPerMs - 2 * 2458);
  p.ur3 = kCyclesPerMs + draw(rng, kUrPeriodCycles);
  p.replay = draw(rng, 819200);  // in 1/819200 of the replay period (a 60 Hz period in cycles)
  for (double& d : p.drum) d = static_cast<double>(draw(rng, 3'000'000)) * 1e-3;
  return p;
}

}  // namespace

Lab::Lab(LabConfig config)
    : config_(std::move(config)),
      frames_(solveScene(config_.scene)),
      ur3_(robotConfig(config_.ur3_robot, ursim::RobotModel::kUr3, config_.scene.ur3_q,
                       frames_.ur3_tcp),
           drawPhases(config_.seed).ur3),
      ur5_(robotConfig(config_.ur5_robot, ursim::RobotModel::kUr5, config_.scene.ur5_q,
                       frames_.ur5_tcp),
           drawPhases(config_.seed).ur5,
           config_.ur5_interface == RobotInterface::kRtde ? config_.rtde_watchdog_hz : 0.0) {
  if (config_.head.samples.size() < 2 || !(config_.head.rate_hz > 0.0)) {
    throw ConfigError("lab: the head trajectory needs at least two samples and a rate");
  }
  // The UR3 takes one replay command per sample: at most one per controller period of 2 ms
  // (e-Series), and not slower than 1 Hz.
  if (!(config_.head.rate_hz >= 1.0 && config_.head.rate_hz <= 500.0)) {
    throw ConfigError("lab: the head trajectory's rate must be 1..500 Hz, got " +
                      std::to_string(config_.head.rate_hz) + " Hz");
  }
  const double bps = config_.board_link_bits_per_s;
  if (!(bps == 0.0 || (bps >= 100e6 && bps <= 100e9))) {
    // Slower links would let a read's exchange reach the UR5 loop's packet 50 us later.
    throw ConfigError("lab: board_link_bits_per_s must be 0 or 100e6..100e9");
  }
  if (config_.knot_cycles < 64 || config_.knot_cycles > ur5_.period) {
    throw ConfigError("lab: knot_cycles must be 64..(the UR5 period in cycles)");
  }
  if (config_.ur5_interface == RobotInterface::kRtde && !(config_.rtde_watchdog_hz > 0.0)) {
    throw ConfigError("lab: the RTDE watchdog frequency must be > 0");
  }
  replay_period_cycles_ = replayPeriodCycles(config_.head.rate_hz);
  const Phases phases = drawPhases(config_.seed);
  replay_phase_ =
      kCyclesPerMs + static_cast<std::uint64_t>(std::llround(static_cast<double>(phases.replay) /
                                                             819200.0 * replay_period_cycles_));
  config_.replay.period_s = 1.0 / config_.head.rate_hz;

  // The plant: six strings on channels 1-6 (drum angle drawn per string), 7 and 8 unused.
  std::array<plant::StringEncoderConfig, plant::kNumChannels> enc{};
  const kin::Vector6 nominal = config_.plantPlatform().lengths(kin::Pose::identity());
  for (int i = 0; i < plant::kNumChannels; ++i) {
    auto& e = enc[static_cast<std::size_t>(i)];
    e = config_.encoder_hw;
    if (i < kin::kNumStrings) {
      e.counts_per_mm = config_.plantPlatform().countsPerMm()[i];
      e.zero_length_mm = nominal[i] - phases.drum[static_cast<std::size_t>(i)] / e.counts_per_mm;
    }
  }
  lines_ = std::make_unique<plant::StringLines>(enc);
  idle_lengths_.fill(kIdleLengthMm);
  plant::ChannelValues l0 = idle_lengths_, v0{};
  for (int i = 0; i < kin::kNumStrings; ++i) l0[static_cast<std::size_t>(i)] = nominal[i];
  lines_->start(l0, v0);
  lines_->setExtender([this](std::uint64_t cycle) { extendPlant(cycle); });

  // The UR5 moves over [t0, t1] whatever the loop answers to packet 0.
  ur5_.stepAhead();

  // The host side (the UR3 side first: the plant may run it ahead during discovery).
  ur3_io_ = std::make_unique<app::UrRobotIo>(ur3_.link, ur3_clock_);
  control::RobotPose origin;
  origin.p_m = frames_.T_ur3_helmet0.translation();
  origin.rotation = frames_.T_ur3_helmet0.linear();
  replay_ = std::make_unique<control::HeadReplayController>(config_.head, origin, config_.replay);
  replay_loop_ = std::make_unique<app::HeadReplayLoop>(*replay_, config_.replay_loop);
  encoder_ = std::make_unique<app::EncoderInterface>(config_.platform, config_.encoder);
  ur5_loop_ = std::make_unique<app::Ur5Loop>(config_.ur5);
  ur5_io_ = std::make_unique<app::UrRobotIo>(ur5_.connection(), clock_);
  ur5_gate_ = std::make_unique<GatedRobotIo>(*ur5_io_, config_.compensate);

  // The firmware and the board client, discovered as on hardware.
  stepper_ = makeBoardStepper(config_.firmware, 0, *lines_, config_.seed);
  LinkConfig link;
  link.wire_bits_per_s = config_.board_link_bits_per_s;
  handler_ = std::make_unique<CoreDatagramHandler>(*stepper_, link, &clock_);
  transport_ = std::make_unique<net::InProcessTransport>(*handler_);
  board_ = std::make_unique<board::Board>(*transport_, kBoardIp);
  if (config_.preload_zero) {
    for (int ch = 1; ch <= kin::kNumStrings; ++ch) board_->preloadEncoder(ch, 0);
  }

  board_source_ = std::make_unique<app::BoardMeasurementSource>(*board_, clock_);
  source_ = std::make_unique<RecordingSource>(*board_source_, sample_);
}

Lab::~Lab() = default;

double Lab::now_s() const noexcept { return static_cast<double>(stepper_->cycle()) / kSysclkHz; }

void Lab::requestStop() { stop_requested_ = true; }

void Lab::setClock(std::uint64_t cycle) {
  clock_.setNs(std::max(clock_.nowNs(), cyclesToNs(static_cast<double>(cycle))));
}

void Lab::relativeAt(double c, kin::Pose& T_ring_helmet, kin::Vector6& twist) const {
  Eigen::Isometry3d T5, T3;
  kin::Vector6 v5, v3;
  ur5_.tcpAt(c, T5, v5);
  ur3_.tcpAt(c, T3, v3);
  const Eigen::Isometry3d Th = frames_.T_world_ur3 * T3;
  const Eigen::Matrix3d& R3 = frames_.T_world_ur3.linear();
  const Eigen::Vector3d vh = R3 * v3.head<3>(), wh = R3 * v3.tail<3>();
  const Eigen::Matrix3d R5t = T5.linear().transpose();
  const Eigen::Vector3d d = Th.translation() - T5.translation();
  T_ring_helmet.translation_mm = 1e3 * (R5t * d);
  T_ring_helmet.rotation = R5t * Th.linear();
  twist.head<3>() = 1e3 * (R5t * (vh - v5.head<3>() - v5.tail<3>().cross(d)));
  twist.tail<3>() = R5t * (wh - v5.tail<3>());
}

kin::Pose Lab::truthAt(std::int64_t t_ns) const {
  kin::Pose p;
  kin::Vector6 v;
  relativeAt(static_cast<double>(t_ns) * (kSysclkHz / 1e9), p, v);
  return p;
}

void Lab::extendPlant(std::uint64_t /*cycle*/) {
  // Every knot of the fixed grid whose motion is known: up to the UR5's horizon (the UR3 runs
  // ahead as far as needed). The knots do not depend on when this is called.
  const std::uint64_t k = config_.knot_cycles;
  for (std::uint64_t c = (lines_->horizon() / k + 1) * k; c <= ur5_.known; c += k) {
    advanceUr3To(c);
    kin::Pose T;
    kin::Vector6 twist, lengths, rates;
    kin::Matrix6 J;
    relativeAt(static_cast<double>(c), T, twist);
    config_.plantPlatform().lengthsAndJacobian(T, lengths, J);
    rates = J * twist;
    plant::ChannelValues l = idle_lengths_, v{};
    for (int i = 0; i < kin::kNumStrings; ++i) {
      l[static_cast<std::size_t>(i)] = lengths[i];
      v[static_cast<std::size_t>(i)] = rates[i];
    }
    lines_->extendTo(c, l, v);
  }
  // The motion before the board's present is no longer needed (two robot cycles kept).
  const std::uint64_t now = stepper_ ? stepper_->cycle() : 0;
  const std::uint64_t keep = now > 2 * kUrPeriodCycles ? now - 2 * kUrPeriodCycles : 0;
  ur5_.trim(keep);
  ur3_.trim(keep);
}

void Lab::advanceUr3To(std::uint64_t cycle) {
  while (ur3_.known < cycle) {
    const std::uint64_t packet_at = ur3_.packetCycle(ur3_.next_packet);
    const std::uint64_t replay_at =
        replay_phase_ + static_cast<std::uint64_t>(std::llround(static_cast<double>(next_replay_) *
                                                                replay_period_cycles_));
    if (packet_at <= replay_at) {
      ur3_.deliverNext();
      if (ur3_observer_ != nullptr) {
        Ur3Record r;
        r.t_ns = cyclesToNs(static_cast<double>(packet_at));
        r.state = &ur3_.link.latest();
        ur3_observer_->onUr3(r);
      }
      ur3_.stepAhead();  // every replay command that arrived before packet_at is queued
      continue;
    }
    replayEvent(replay_at, nullptr);
  }
}

void Lab::replayEvent(std::uint64_t cycle, LabObserver* /*observer*/) {
  ur3_clock_.setNs(std::max(ur3_clock_.nowNs(), cyclesToNs(static_cast<double>(cycle))));
  ur3_.setArrivalTime(ur3_.controllerTime(static_cast<double>(cycle)));
  const std::size_t k = next_replay_++;
  const app::HeadReplayStep& step = replay_loop_->runOnce(*ur3_io_, k, ur3_clock_.nowNs());
  ++stats_.replay_steps;
  if (ur3_observer_ != nullptr) ur3_observer_->onReplay(step);
}

void Lab::encoderEvent(std::uint64_t cycle, LabObserver* observer) {
  stepper_->advanceTo(cycle);
  setClock(cycle);
  const bool ok = encoder_->runOnce(*source_, box_);
  ++stats_.encoder_cycles;
  if (!ok) ++stats_.read_failures;
  if (observer != nullptr) {
    EncoderRecord r;
    r.t_ns = clock_.nowNs();
    r.read_ok = ok;
    r.measurement = &encoder_->last();
    r.feedback = &board_source_->lastFeedback();
    r.sample = &sample_;
    relativeAt(static_cast<double>(r.t_ns) * (kSysclkHz / 1e9), r.truth, r.truth_twist);
    r.truth_lengths = config_.plantPlatform().lengths(r.truth);
    observer->onEncoder(r);
  }
}

void Lab::ur5Event(std::uint64_t cycle, LabObserver* observer) {
  setClock(cycle);
  ur5_.setArrivalTime(ur5_.controllerTime(static_cast<double>(cycle)));
  ur5_.deliverNext();
  if (stop_requested_) {
    ur5_loop_->requestStop(clock_.nowNs());
    stop_requested_ = false;
  }
  if (observer != nullptr && !ur5_loop_->stopped()) {
    if (const std::uint64_t lost = observer->rowsLost(); lost > 0) {
      ur5_loop_->reportStop(control::SafetyEvent{clock_.nowNs(), control::SafetyReason::kLogFailed,
                                                 static_cast<double>(lost), 0.0});
    }
  }
  ur5_loop_->runOnce(*ur5_gate_, box_, clock_, 0);
  ++stats_.ur5_cycles;
  if (observer != nullptr) {
    Ur5Record r;
    r.t_ns = clock_.nowNs();
    r.state = &ur5_.connection().latest();
    r.cycle = &ur5_loop_->last();
    r.sent = config_.compensate;
    observer->onUr5(r);
  }
  // The loop's answer arrived at t_j: the step [t_(j+1), t_(j+2)] can be taken now.
  while (ur5_.known < ur5_.packetCycle(ur5_.next_packet + 1)) ur5_.stepAhead();
}

void Lab::run(double duration_s, LabObserver* observer, const std::atomic<bool>* stop) {
  const auto wall0 = std::chrono::steady_clock::now();
  ur3_observer_ = observer;
  auto end = static_cast<std::uint64_t>(std::llround(duration_s * kSysclkHz));
  bool go = true, stopping = false;
  while (go) {
    const std::uint64_t read_at = next_read_ * kCyclesPerMs;
    const std::uint64_t ur5_at = ur5_.packetCycle(ur5_.next_packet);
    if (std::min(read_at, ur5_at) > end) break;
    if (stop != nullptr && !stopping && stop->load(std::memory_order_relaxed)) {
      // An operator stop: the UR5 loop latches it at its next cycle; 0.2 s more, then end.
      requestStop();
      stopping = true;
      end = std::min(end, std::min(read_at, ur5_at) + 200 * kCyclesPerMs);
    }
    if (read_at <= ur5_at) {
      encoderEvent(read_at, observer);
      ++next_read_;
      if (observer != nullptr && !observer->onMillisecond(clock_.nowNs())) go = false;
    } else {
      ur5Event(ur5_at, observer);
    }
  }
  // The UR3 side's records up to the end.
  advanceUr3To(std::min(end, ur5_.known));
  ur3_observer_ = nullptr;
  stats_.board_cycles = stepper_->cycle();
  if (const auto* m = dynamic_cast<const ModelBoard*>(stepper_.get())) {
    stats_.board_channel_cycles_evaluated = m->evaluatedChannelCycles();
  }
  stats_.string_edges = lines_->edges();
  stats_.lines_past_horizon = lines_->queriesPastHorizon();
  stats_.wedged = handler_->counters().wedged;
  stats_.simulated_s = static_cast<double>(stepper_->cycle()) / kSysclkHz;
  stats_.wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
}

}  // namespace petmoco::cosim
