// SPDX-License-Identifier: MIT
// petmoco-track's connection to the UR5 controller: the real-time interface (port 30003, 125 Hz)
// or RTDE (port 30004, 500 Hz on an e-Series) with petmoco's register-driven control program.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "petmoco/ur/command.hpp"
#include "petmoco/ur/connection.hpp"

namespace petmoco::ur {
class RtClient;
class RtdeClient;
class TcpStream;
}  // namespace petmoco::ur

namespace petmoco::track {

struct RobotLinkOptions {
  std::string host;
  /// The real-time interface; with RTDE the URScript port the control program and the final
  /// stop are sent to (30003, as ur_rtde's script client; 30001/30002 take URScript as well).
  std::uint16_t script_port = 30003;
  bool rtde = false;
  std::uint16_t rtde_port = 30004;
  /// RTDE: the output frequency asked for and the control program's period (one loop cycle per
  /// data package).
  double rtde_frequency_hz = 500.0;
  /// RTDE: the control program's watchdog on its sequence register (no command for 1 / this:
  /// the program stops, and with it the robot).
  double rtde_watchdog_hz = 10.0;
  /// RTDE: how long the control program may take to play after it was sent.
  std::chrono::milliseconds program_start_timeout{2000};
  ur::CommandLimits limits{};
  /// stopl's deceleration for the commands outside the loop (before it starts, at the end).
  double stop_deceleration_m_s2 = 2.0;
};

/// One UR5 connection for the loop. The real-time path: connect() connects and waits for the
/// first packet; arm() and disarm() do nothing (the last speedl runs out after its t). The RTDE
/// path: connect() negotiates protocol 2, reads the controller version and sets up the output and
/// input recipes (nothing moves, nothing is started); arm() starts synchronisation, writes a stop
/// command into the registers, sends the control program to the script port and waits until it
/// plays and has seen the registers; disarm() ends it with a stopl one-liner on the script port
/// (a new program replaces the running one) and closes the connection.
class RobotLink {
 public:
  explicit RobotLink(RobotLinkOptions options);
  ~RobotLink();
  RobotLink(const RobotLink&) = delete;
  RobotLink& operator=(const RobotLink&) = delete;

  /// @throws petmoco::Error (NetworkError, TimeoutError, ProtocolError) with what failed.
  void connect();
  /// @throws petmoco::Error; the program is then not running (or stopped by its watchdog).
  void arm();
  /// Before an operator's clear resumes motion: with RTDE, a control program that no longer plays
  /// (its watchdog after a stall of the host, a protective stop: the controller ends it) is sent
  /// again and awaited as in arm(), a stop in the registers meanwhile. Real-time path, or the
  /// program still playing: nothing. Never throws; false (and `why`) if it does not play again.
  bool rearm(std::string& why) noexcept;
  /// How often rearm() sent the program again.
  int restarts() const noexcept { return restarts_; }
  /// Never throws; false (and `why`) if the stop could not be sent.
  bool disarm(std::string& why) noexcept;

  /// The connection the loop runs on (valid after connect()).
  ur::RobotConnection& connection() noexcept;
  /// False once the controller closed the connection.
  bool open() const noexcept;
  /// "real-time interface HOST:PORT" or "RTDE HOST:PORT (URControl X.Y, N Hz), ...".
  std::string describe() const;

 private:
  void startProgram();
  RobotLinkOptions o_;
  std::unique_ptr<ur::RtClient> rt_;
  std::unique_ptr<ur::TcpStream> stream_;
  std::unique_ptr<ur::RtdeClient> rtde_;
  bool armed_ = false;
  int restarts_ = 0;
};

}  // namespace petmoco::track
