// SPDX-License-Identifier: MIT
// RtdeClient: a RobotConnection over RTDE (port 30004, protocol 2): version negotiation, output
// and input recipes, start; then robot state from data packages and commands into the registers
// of the petmoco control program (rtde_program.hpp).
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <string>

#include "petmoco/ur/byte_stream.hpp"
#include "petmoco/ur/connection.hpp"
#include "petmoco/ur/rtde_program.hpp"
#include "petmoco/ur/rtde_protocol.hpp"

namespace petmoco::ur {

struct RtdeClientConfig {
  /// Output frequency asked for in the output setup (the controller sends at most its control
  /// rate: 125 Hz CB3, 500 Hz e-Series).
  double frequency_hz = 500.0;
  /// Longest wait for each set-up reply.
  std::chrono::milliseconds reply_timeout{1000};
  CommandLimits limits{};
  /// Controller period for the missed-cycle count; 0 = 1 / frequency_hz.
  double period_s = 0.0;
};

/// RTDE-specific counters (besides ConnectionStats).
struct RtdeStats {
  std::uint64_t data_packages = 0;        ///< 'U' packages decoded into a state.
  std::uint64_t bad_data_packages = 0;    ///< 'U' with a wrong recipe id or size.
  std::uint64_t text_messages = 0;        ///< 'M' from the controller.
  std::uint64_t other_packages = 0;       ///< Late replies and anything else after set-up.
  std::uint64_t input_packages_sent = 0;  ///< Command packages written.
};

/// The RTDE client. setup() is set-up (throws); waitForState() and send() are the per-cycle path:
/// no allocation, no exception, no lock. The output recipe is fixed (the fields RobotState holds:
/// timestamp, target/actual q and qd, actual/target TCP pose and speed, digital inputs, joint
/// temperatures, robot/joint/safety mode, safety status, speed scaling, runtime state and the
/// control program's acknowledge register); the input recipe is controlInputRecipe().
/// send() writes a command into the registers, with an incremented sequence register, after the
/// same checks and limits as the real-time client's formatCommand.
class RtdeClient final : public RobotConnection {
 public:
  /// `stream` must be open and outlive the client.
  explicit RtdeClient(ByteStream& stream, RtdeClientConfig config = {});

  /// Negotiates protocol 2, reads the controller version, sets up the output recipe (at
  /// config.frequency_hz) and the input recipe, and starts synchronisation.
  /// @throws ProtocolError when the controller refuses protocol 2, a variable is NOT_FOUND or
  ///         IN_USE, a type differs from the expected one, or a reply is malformed.
  /// @throws TimeoutError when a reply does not come within config.reply_timeout.
  /// @throws NetworkError when the stream closes.
  void setup();
  /// The set-up without the start: protocol, controller version (an output frequency above the
  /// controller's control rate, 125 Hz for 3.x and 500 Hz for 5.x, is a ProtocolError), recipes.
  /// @throws as setup().
  void configure();
  /// Starts synchronisation after configure() (or a pause()). @throws as setup().
  void start();
  /// Pauses synchronisation ('P'); set-up path. @throws as setup().
  void pause();

  bool waitForState(std::chrono::microseconds timeout) noexcept override;
  const RobotState& latest() const noexcept override { return latest_; }
  bool hasState() const noexcept override { return has_state_; }
  bool send(const Command& command) noexcept override;
  const ConnectionStats& stats() const noexcept override { return stats_; }

  const RtdeStats& rtdeStats() const noexcept { return rtde_stats_; }
  const rtde::ControllerVersion& controllerVersion() const noexcept { return version_; }
  /// output_int_register_24 of the latest state: the last command sequence the control program
  /// saw (-1 after it started, before any command).
  std::int32_t acknowledged() const noexcept { return acknowledged_; }
  /// The sequence number the next send() writes.
  std::int32_t nextSequence() const noexcept { return sequence_ + 1; }
  /// The newest text message ('M') from the controller (NUL-terminated, cut to 255 bytes).
  const char* lastText() const noexcept { return last_text_.data(); }
  const RtdeClientConfig& config() const noexcept { return config_; }
  /// The registers of the last command sent.
  const rtde::ControlRegisters& lastRegisters() const noexcept { return last_registers_; }

  /// The output recipe's variable names, comma-separated (what setup() asks for).
  static std::string_view outputRecipe() noexcept;

 private:
  rtde::PackageView awaitReply(rtde::PackageType type);
  void writeAll(const std::uint8_t* data, std::size_t n);
  void handle(const rtde::PackageView& package) noexcept;
  void decodeState(const rtde::PackageView& package) noexcept;

  ByteStream* stream_;
  RtdeClientConfig config_;
  rtde::Framer framer_;
  rtde::Recipe output_{};
  rtde::Recipe input_{};
  rtde::ControllerVersion version_{};
  RobotState latest_{};
  bool has_state_ = false;
  bool started_ = false;
  bool has_time_ = false;
  double last_time_ = 0.0;
  std::int32_t acknowledged_ = -1;
  std::int32_t sequence_ = 0;
  rtde::ControlRegisters last_registers_{};
  ConnectionStats stats_{};
  RtdeStats rtde_stats_{};
  std::array<char, 256> last_text_{};
  std::array<std::uint8_t, 512> out_{};
};

}  // namespace petmoco::ur
