// SPDX-License-Identifier: MIT
// The control interfaces over the real clients: a board::Board as control::MeasurementSource and
// a ur::RobotConnection as control::RobotIo.
#pragma once

#include "petmoco/board/board.hpp"
#include "petmoco/control/io.hpp"
#include "petmoco/rt/clock.hpp"
#include "petmoco/ur/connection.hpp"

namespace petmoco::app {

/// Ticks between an encoder edge and the update of the edge-timing registers: the debounce filter
/// (9) plus the synchroniser and decoder (3), docs/registers.md, plus half a tick for sampling.
inline constexpr double kEdgeFilterDelayTicks = 12.5;

/// One channel's PERIOD/QTR1/QTR5/RUN as the edge-timing estimator takes them
/// (durations with the firmware's cycles - 1 per quarter undone, validity from the flags).
filter::EdgeTiming edgeTimingOf(const board::ChannelFeedback& channel, double tick_s) noexcept;

/// Reads one 60-quadlet feedback block per read(). String i (0-based) is board channel i + 1; the
/// counts are used as the board reports them (relative to 0x800000), so the encoders must read 0
/// at the nominal pose (index homing or a preload). Count rates are the board's edge-timing
/// velocity (4/period, stock dVRK rules); the edge timing of each channel goes along for the
/// edge-timing estimator (edgeTimingOf). The sample time is the host clock at the end of the read.
/// Allocation-free, never throws (Board::readFeedback is the per-cycle path).
class BoardMeasurementSource final : public control::MeasurementSource {
 public:
  /// `board` and `clock` must outlive the source.
  BoardMeasurementSource(board::Board& board, rt::Clock& clock) noexcept
      : board_(&board), clock_(&clock) {}
  bool read(control::EncoderSample& out) noexcept override;
  const board::Feedback& lastFeedback() const noexcept { return feedback_; }

 private:
  board::Board* board_;
  rt::Clock* clock_;
  board::Feedback feedback_;
};

/// The UR real-time stream and URScript sink as RobotIo. The TCP pose comes from
/// tool_vector_actual (position and rotation vector), the twist from TCP_speed_actual; ready is
/// robot mode RUNNING and safety mode NORMAL (each only when the packet carries it). kSpeedl goes
/// out as speedl(twist, a, t), kStop as stopl(a); the connection's own checks and clamps apply
/// after the loop's. The state time is the host clock when the packet was taken.
class UrRobotIo final : public control::RobotIo {
 public:
  /// `connection` and `clock` must outlive the adapter.
  UrRobotIo(ur::RobotConnection& connection, rt::Clock& clock) noexcept
      : connection_(&connection), clock_(&clock) {}
  bool waitForState(control::RobotState& out, std::int64_t timeout_ns) noexcept override;
  bool send(const control::RobotCommand& command) noexcept override;
  /// The state conversion alone (for tests and logs).
  static void convert(const ur::RobotState& in, control::RobotState& out) noexcept;

 private:
  ur::RobotConnection* connection_;
  rt::Clock* clock_;
};

}  // namespace petmoco::app
