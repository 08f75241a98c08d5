// SPDX-License-Identifier: MIT
// RobotConnection (latest state, send command) and the stream decoder its implementations share.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>

#include "petmoco/ur/command.hpp"
#include "petmoco/ur/framer.hpp"
#include "petmoco/ur/rt_packet.hpp"

namespace petmoco::ur {

/// Counters of one connection (monotonic over reconnects).
struct ConnectionStats {
  std::uint64_t packets = 0;           ///< Packets decoded into a state.
  std::uint64_t decode_errors = 0;     ///< Framed packets that did not decode.
  std::uint64_t resyncs = 0;           ///< From the framer.
  std::uint64_t garbage_bytes = 0;     ///< From the framer.
  std::uint64_t missed_cycles = 0;     ///< Controller cycles with no packet, from `time` steps.
  std::uint64_t time_regressions = 0;  ///< Packets whose time did not advance.
  std::uint64_t bytes_received = 0;
  std::uint64_t commands_sent = 0;
  std::uint64_t commands_clamped = 0;
  std::uint64_t commands_replaced_by_stop = 0;
  std::uint64_t send_failures = 0;  ///< Commands not (fully) written.
  std::uint64_t disconnects = 0;
};

/// Turns stream bytes into the latest RobotState: framing, decode, missed-cycle count from the
/// controller time (a step of k periods means k-1 missed). Fixed storage, never allocates or
/// throws.
class RtStream {
 public:
  /// `period_s` = 0: the version's nominal period (8 ms; 2 ms for 5.10).
  explicit RtStream(RtVersion expected = RtVersion::kUnknown, double period_s = 0.0) noexcept
      : framer_(expected), expected_(expected), period_s_(period_s) {}

  /// Feeds bytes; returns the number of new states decoded.
  std::size_t feed(const std::uint8_t* data, std::size_t n, ConnectionStats& stats) noexcept;
  /// Reading straight into the framer (see RtFramer::writePtr).
  RtFramer& framer() noexcept { return framer_; }
  /// Cuts and decodes all complete packets after a framer().commit().
  std::size_t drain(ConnectionStats& stats) noexcept;
  /// After a reconnect: forget partial bytes, the detected version and the last time.
  void reset() noexcept;

  const RobotState& latest() const noexcept { return latest_; }
  bool hasState() const noexcept { return has_state_; }
  double period() const noexcept;

 private:
  RtFramer framer_;
  RtVersion expected_;
  double period_s_;
  RobotState latest_{};
  RobotState scratch_{};
  bool has_state_ = false;
  bool has_time_ = false;
  double last_time_ = 0.0;
  std::uint64_t last_resyncs_ = 0;
  std::uint64_t last_garbage_ = 0;
};

/// A UR controller as a control loop sees it. The socket client and the in-process binding to the
/// simulator implement it, so the same control code runs networked and in lock-step.
class RobotConnection {
 public:
  virtual ~RobotConnection() = default;

  /// Waits at most `timeout` for new state (0 = just look). True when latest() has changed.
  /// Per-cycle path: never allocates or throws.
  virtual bool waitForState(std::chrono::microseconds timeout) noexcept = 0;
  /// The most recent decoded state (hasState() false before the first).
  virtual const RobotState& latest() const noexcept = 0;
  virtual bool hasState() const noexcept = 0;
  /// Checks, clamps, formats and sends one command line. False if it could not be sent.
  virtual bool send(const Command& command) noexcept = 0;
  virtual const ConnectionStats& stats() const noexcept = 0;
};

/// Why runLoop() returned.
enum class LoopExit : std::uint8_t { kStopped, kTimeout, kSendFailed };

/// The library-paced loop (libfranka's run(callback)): waits for each new state and calls
/// `step(state, command)`; `step` returns false to stop, otherwise `command` is sent. Paced by the
/// controller's packets: no packet within `timeout` ends the loop with kTimeout (the caller then
/// stops the robot: the last speedl runs out after its t). Allocation-free when `step` is.
template <typename Step>
LoopExit runLoop(RobotConnection& connection, Step&& step, std::chrono::microseconds timeout) {
  for (;;) {
    if (!connection.waitForState(timeout)) return LoopExit::kTimeout;
    Command command = StopL{};
    if (!step(connection.latest(), command)) return LoopExit::kStopped;
    if (!connection.send(command)) return LoopExit::kSendFailed;
  }
}

}  // namespace petmoco::ur
