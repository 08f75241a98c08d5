// SPDX-License-Identifier: MIT
// RtdeClient: RTDE set-up handshake, data packages -> RobotState, commands -> input registers.
#include "petmoco/ur/rtde_client.hpp"

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "petmoco/error.hpp"
#include "petmoco/ur/rtde_variables.hpp"

namespace petmoco::ur {
namespace {

using rtde::DataType;
using rtde::PackageType;

// The output recipe, in order; the enum below indexes it.
constexpr std::string_view kOutputRecipe =
    "timestamp,target_q,target_qd,actual_q,actual_qd,actual_TCP_pose,actual_TCP_speed,"
    "target_TCP_pose,target_TCP_speed,actual_digital_input_bits,joint_temperatures,robot_mode,"
    "joint_mode,safety_mode,safety_status,speed_scaling,runtime_state,output_int_register_24";

enum Field : std::size_t {
  kTimestamp,
  kTargetQ,
  kTargetQd,
  kActualQ,
  kActualQd,
  kActualTcpPose,
  kActualTcpSpeed,
  kTargetTcpPose,
  kTargetTcpSpeed,
  kDigitalInputs,
  kJointTemperatures,
  kRobotMode,
  kJointMode,
  kSafetyMode,
  kSafetyStatus,
  kSpeedScaling,
  kRuntimeState,
  kAcknowledge,
  kNumFields
};

std::string packageName(PackageType t) { return std::string(1, static_cast<char>(t)); }

// Checks a setup reply's types against the controller's variable table for our names.
void checkRecipe(std::string_view names, std::string_view types, rtde::Direction direction,
                 rtde::Recipe& recipe, const char* what) {
  std::size_t bad = 0;
  const rtde::RecipeStatus status = rtde::parseTypeList(types, recipe, &bad);
  std::string bad_name;
  rtde::forEachName(names, [&](std::size_t i, std::string_view n) {
    if (i == bad) bad_name = std::string(n);
  });
  switch (status) {
    case rtde::RecipeStatus::kOk:
      break;
    case rtde::RecipeStatus::kNotFound:
      throw ProtocolError(std::string("rtde: ") + what + " variable '" + bad_name +
                          "' is NOT_FOUND on this controller");
    case rtde::RecipeStatus::kInUse:
      throw ProtocolError(std::string("rtde: ") + what + " variable '" + bad_name +
                          "' is IN_USE (claimed by a fieldbus or another RTDE client)");
    case rtde::RecipeStatus::kBadType:
    case rtde::RecipeStatus::kTooMany:
      throw ProtocolError(std::string("rtde: malformed ") + what + " setup reply '" +
                          std::string(types.substr(0, 80)) + "'");
  }
  std::size_t count = 0;
  rtde::forEachName(names, [&](std::size_t i, std::string_view n) {
    ++count;
    rtde::DataType expected{};
    if (!rtde::lookupVariable(n, direction, expected) || i >= recipe.count ||
        recipe.types[i] != expected) {
      throw ProtocolError(std::string("rtde: ") + what + " variable '" + std::string(n) +
                          "' has type " +
                          (i < recipe.count ? std::string(rtde::dataTypeName(recipe.types[i]))
                                            : std::string("(missing)")) +
                          ", expected " + std::string(rtde::dataTypeName(expected)));
    }
  });
  if (count != recipe.count) {
    throw ProtocolError(std::string("rtde: ") + what + " setup reply has " +
                        std::to_string(recipe.count) + " types for " + std::to_string(count) +
                        " variables");
  }
}

void copy6(const rtde::DataReader& r, std::size_t f, std::array<double, 6>& out) noexcept {
  r.getVector(f, out.data());
}

}  // namespace

std::string_view RtdeClient::outputRecipe() noexcept { return kOutputRecipe; }

RtdeClient::RtdeClient(ByteStream& stream, RtdeClientConfig config)
    : stream_(&stream), config_(config) {}

void RtdeClient::writeAll(const std::uint8_t* data, std::size_t n) {
  if (n == 0) throw ProtocolError("rtde: a set-up package does not fit");
  if (!stream_->write(data, n)) throw NetworkError("rtde: the connection is closed");
}

rtde::PackageView RtdeClient::awaitReply(PackageType type) {
  const auto deadline = std::chrono::steady_clock::now() + config_.reply_timeout;
  for (;;) {
    rtde::PackageView p;
    while (framer_.next(p)) {
      if (p.type == static_cast<std::uint8_t>(type)) return p;
      handle(p);  // text messages (and stray packages) meanwhile
    }
    if (framer_.broken()) throw ProtocolError("rtde: malformed package header from the controller");
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) {
      throw TimeoutError("rtde: no reply to '" + packageName(type) + "' within " +
                         std::to_string(config_.reply_timeout.count()) + " ms");
    }
    const long n =
        stream_->read(framer_.writePtr(), framer_.writable(),
                      std::chrono::duration_cast<std::chrono::microseconds>(deadline - now));
    if (n < 0) throw NetworkError("rtde: the controller closed the connection");
    framer_.commit(static_cast<std::size_t>(n));
    stats_.bytes_received += static_cast<std::uint64_t>(n);
  }
}

void RtdeClient::setup() {
  configure();
  start();
}

void RtdeClient::configure() {
  started_ = false;
  // 'V': protocol 2.
  writeAll(out_.data(),
           rtde::encodeRequestProtocolVersion(out_.data(), out_.size(), rtde::kProtocolVersion));
  bool accepted = false;
  if (!rtde::decodeAcceptReply(awaitReply(PackageType::kRequestProtocolVersion), accepted)) {
    throw ProtocolError("rtde: malformed reply to the protocol version request");
  }
  if (!accepted) throw ProtocolError("rtde: the controller refused RTDE protocol version 2");

  // 'v': controller version.
  writeAll(out_.data(), rtde::encodeGetUrControlVersion(out_.data(), out_.size()));
  if (!rtde::decodeUrControlVersion(awaitReply(PackageType::kGetUrControlVersion), version_)) {
    throw ProtocolError("rtde: malformed controller version reply");
  }
  // A CB3 (URControl 3.x) runs its control loop at 125 Hz, an e-Series (5.x) at 500 Hz; RTDE sends
  // at most the control rate, so a faster output frequency is a mismatch of robot and settings.
  const double control_hz = version_.major >= 5 ? 500.0 : 125.0;
  if (config_.frequency_hz > control_hz + 1e-9) {
    throw ProtocolError("rtde: the controller (URControl " + std::to_string(version_.major) + "." +
                        std::to_string(version_.minor) + ") runs at " +
                        std::to_string(static_cast<int>(control_hz)) +
                        " Hz, below the output frequency asked for (" +
                        std::to_string(static_cast<int>(std::lround(config_.frequency_hz))) +
                        " Hz; 500 Hz needs an e-Series, 5.x)");
  }

  // 'O': output recipe at the frequency.
  if (!(config_.frequency_hz > 0.0) || !std::isfinite(config_.frequency_hz)) {
    throw ConfigError("rtde: the output frequency must be positive");
  }
  std::vector<std::uint8_t> big(rtde::kMaxPackageSize);
  writeAll(big.data(),
           rtde::encodeSetupOutputs(big.data(), big.size(), config_.frequency_hz, kOutputRecipe));
  std::uint8_t id = 0;
  std::string_view types;
  {
    const rtde::PackageView reply = awaitReply(PackageType::kSetupOutputs);
    if (!rtde::decodeSetupReply(reply, id, types)) {
      throw ProtocolError("rtde: malformed output setup reply");
    }
    const std::string copy(types);
    checkRecipe(kOutputRecipe, copy, rtde::Direction::kOutput, output_, "output");
  }
  output_.id = id;
  if (output_.count != kNumFields) throw ProtocolError("rtde: output recipe size mismatch");

  // 'I': input recipe (the control program's registers).
  const std::string_view inputs = rtde::controlInputRecipe();
  writeAll(big.data(), rtde::encodeSetupInputs(big.data(), big.size(), inputs));
  {
    const rtde::PackageView reply = awaitReply(PackageType::kSetupInputs);
    if (!rtde::decodeSetupReply(reply, id, types)) {
      throw ProtocolError("rtde: malformed input setup reply");
    }
    const std::string copy(types);
    checkRecipe(inputs, copy, rtde::Direction::kInput, input_, "input");
  }
  if (id == 0) throw ProtocolError("rtde: the input setup reply has recipe id 0 (refused)");
  if (input_.count != rtde::kControlInputFields) {
    throw ProtocolError("rtde: input recipe size mismatch");
  }
  input_.id = id;
}

void RtdeClient::start() {
  if (output_.count == 0 || input_.id == 0) throw ProtocolError("rtde: start before configure");
  // 'S': start.
  writeAll(out_.data(), rtde::encodeStart(out_.data(), out_.size()));
  bool accepted = false;
  if (!rtde::decodeAcceptReply(awaitReply(PackageType::kStart), accepted)) {
    throw ProtocolError("rtde: malformed start reply");
  }
  if (!accepted) throw ProtocolError("rtde: the controller refused to start synchronisation");
  started_ = true;
  has_time_ = false;
}

void RtdeClient::pause() {
  writeAll(out_.data(), rtde::encodePause(out_.data(), out_.size()));
  bool accepted = false;
  if (!rtde::decodeAcceptReply(awaitReply(PackageType::kPause), accepted) || !accepted) {
    throw ProtocolError("rtde: the controller refused to pause");
  }
  started_ = false;
}

void RtdeClient::decodeState(const rtde::PackageView& p) noexcept {
  rtde::DataReader r;
  if (!r.bind(output_, p)) {
    ++rtde_stats_.bad_data_packages;
    ++stats_.decode_errors;
    return;
  }
  RobotState& s = latest_;
  s.version = RtVersion::kUnknown;
  s.time_s = r.getDouble(kTimestamp);
  copy6(r, kTargetQ, s.q_target);
  copy6(r, kTargetQd, s.qd_target);
  copy6(r, kActualQ, s.q_actual);
  copy6(r, kActualQd, s.qd_actual);
  copy6(r, kActualTcpPose, s.tcp_pose);
  copy6(r, kActualTcpSpeed, s.tcp_speed);
  copy6(r, kTargetTcpPose, s.tcp_pose_target);
  copy6(r, kTargetTcpSpeed, s.tcp_speed_target);
  s.digital_input_bits = r.getUint64(kDigitalInputs);
  copy6(r, kJointTemperatures, s.motor_temperatures);
  s.robot_mode = static_cast<int>(r.getInt(kRobotMode));
  std::int64_t modes[6];
  r.getIntVector(kJointMode, modes);
  for (std::size_t i = 0; i < 6; ++i) s.joint_modes[i] = static_cast<int>(modes[i]);
  s.safety_mode = static_cast<int>(r.getInt(kSafetyMode));
  s.safety_status = static_cast<int>(r.getInt(kSafetyStatus));
  s.speed_scaling = r.getDouble(kSpeedScaling);
  s.runtime_state = static_cast<int>(r.getInt(kRuntimeState));
  acknowledged_ = static_cast<std::int32_t>(r.getInt(kAcknowledge));
  s.has_tcp_target = s.has_robot_mode = s.has_joint_modes = s.has_safety_mode = true;
  s.has_speed_scaling = s.has_safety_status = s.has_runtime_state = true;
  s.has_program_state = false;

  const double t = s.time_s;
  const double period = config_.period_s > 0.0 ? config_.period_s : 1.0 / config_.frequency_hz;
  if (has_time_ && std::isfinite(t)) {
    const double steps = (t - last_time_) / period;
    if (steps < 0.5) {
      ++stats_.time_regressions;
    } else {
      const double k = std::round(steps);
      if (k > 1.0 && k < 1.0e9) stats_.missed_cycles += static_cast<std::uint64_t>(k) - 1;
    }
  }
  if (std::isfinite(t)) {
    last_time_ = t;
    has_time_ = true;
  }
  has_state_ = true;
  ++stats_.packets;
  ++rtde_stats_.data_packages;
}

void RtdeClient::handle(const rtde::PackageView& p) noexcept {
  if (p.type == static_cast<std::uint8_t>(PackageType::kDataPackage)) {
    if (started_) {
      decodeState(p);
    } else {
      ++rtde_stats_.other_packages;
    }
    return;
  }
  if (p.type == static_cast<std::uint8_t>(PackageType::kTextMessage)) {
    std::string_view message, source;
    rtde::MessageLevel level{};
    ++rtde_stats_.text_messages;
    if (rtde::decodeTextMessage(p, message, source, level)) {
      const std::size_t n =
          message.size() < last_text_.size() - 1 ? message.size() : last_text_.size() - 1;
      std::memcpy(last_text_.data(), message.data(), n);
      last_text_[n] = '\0';
    }
    return;
  }
  ++rtde_stats_.other_packages;
}

bool RtdeClient::waitForState(std::chrono::microseconds timeout) noexcept {
  if (!stream_->isOpen() || !started_) return false;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::uint64_t before = rtde_stats_.data_packages;
  int drains = 0;  // bounded: a peer that never pauses cannot keep us here
  for (;;) {
    rtde::PackageView p;
    while (framer_.next(p)) handle(p);
    if (framer_.broken()) {
      // Unrecoverable framing: count it as a decode error and drop the connection's state.
      ++stats_.decode_errors;
      ++stats_.disconnects;
      started_ = false;
      return rtde_stats_.data_packages > before;
    }
    if (rtde_stats_.data_packages > before) {
      // Drain what is already here without waiting (the newest state wins).
      if (++drains > 8) return true;
      const long n =
          stream_->read(framer_.writePtr(), framer_.writable(), std::chrono::microseconds(0));
      if (n > 0) {
        framer_.commit(static_cast<std::size_t>(n));
        stats_.bytes_received += static_cast<std::uint64_t>(n);
        continue;
      }
      return true;
    }
    const auto now = std::chrono::steady_clock::now();
    const auto left = now >= deadline
                          ? std::chrono::microseconds(0)
                          : std::chrono::duration_cast<std::chrono::microseconds>(deadline - now);
    const long n = stream_->read(framer_.writePtr(), framer_.writable(), left);
    if (n < 0) {
      ++stats_.disconnects;
      started_ = false;
      return false;
    }
    if (n == 0) return false;
    framer_.commit(static_cast<std::size_t>(n));
    stats_.bytes_received += static_cast<std::uint64_t>(n);
  }
}

bool RtdeClient::send(const Command& command) noexcept {
  if (!started_ || !stream_->isOpen()) {
    ++stats_.send_failures;
    return false;
  }
  bool clamped = false;
  bool stop = false;
  const std::int32_t seq = sequence_ == 0x7FFFFFFF ? 1 : sequence_ + 1;
  const rtde::ControlRegisters regs =
      rtde::toControlRegisters(command, config_.limits, seq, &clamped, &stop);
  if (clamped) ++stats_.commands_clamped;
  if (stop) ++stats_.commands_replaced_by_stop;
  rtde::DataWriter w(out_.data(), out_.size(), input_);
  w.setInt(0, static_cast<std::int64_t>(regs.command));
  w.setInt(1, regs.sequence);
  for (std::size_t i = 0; i < 6; ++i) w.setDouble(2 + i, regs.twist[i]);
  w.setDouble(8, regs.acceleration);
  w.setDouble(9, regs.time_s);
  w.setDouble(10, regs.angular_acceleration);
  const std::size_t n = w.finish();
  if (n == 0 || !stream_->write(out_.data(), n)) {
    ++stats_.send_failures;
    return false;
  }
  sequence_ = seq;
  last_registers_ = regs;
  ++stats_.commands_sent;
  ++rtde_stats_.input_packages_sent;
  return true;
}

}  // namespace petmoco::ur
