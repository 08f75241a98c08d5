// SPDX-License-Identifier: MIT
// URScript motion commands (speedl, stopl, stopj): checks, clamping and fixed-decimal formatting.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <variant>

namespace petmoco::ur {

/// speedl(xd, a, t[, aRot]): accelerate the TCP linearly (Cartesian) to `twist` and hold it; the
/// program ends after `time_s` (0 = no time argument: returns when the speed is reached).
struct SpeedL {
  std::array<double, 6> twist{};  ///< (vx, vy, vz) m/s, (wx, wy, wz) rad/s, base frame.
  double acceleration = 1.4;      ///< Tool linear acceleration, m/s^2.
  double time_s = 0.1;
  double angular_acceleration = 0.0;  ///< rad/s^2; 0 = not sent (the robot uses `acceleration`).
};

/// stopl(a): decelerate the tool to rest at `deceleration` m/s^2.
struct StopL {
  double deceleration = 2.0;
};

/// stopj(a): decelerate the joints to rest at `deceleration` rad/s^2.
struct StopJ {
  double deceleration = 2.0;
};

using Command = std::variant<SpeedL, StopL, StopJ>;

/// What a command may ask for; it is clamped to these before it is formatted.
struct CommandLimits {
  double max_linear_speed = 0.5;            ///< m/s
  double max_angular_speed = 1.0;           ///< rad/s
  double max_linear_acceleration = 10.0;    ///< m/s^2
  double max_angular_acceleration = 10.0;   ///< rad/s^2
  double max_time_s = 1.0;                  ///< Longest speedl time argument.
  double max_stop_deceleration = 10.0;      ///< m/s^2 (stopl) and rad/s^2 (stopj)
  double fallback_stop_deceleration = 2.0;  ///< Used when a command is not finite.
};

/// Line styles.
enum class CommandStyle : std::uint8_t {
  kUrScript,          ///< "speedl([vx,vy,vz,wx,wy,wz],a,t)\n" with `decimals` decimals.
  kSawUniversalRobot  ///< sawUniversalRobot's bytes: "speedl([%6.4f, ...], %6.4f, 0.1)\n".
};

struct FormatOptions {
  CommandStyle style = CommandStyle::kUrScript;
  int decimals = 6;  ///< kUrScript only, 1..9.
};

/// What formatCommand did.
struct FormatResult {
  std::size_t length = 0;         ///< Characters written (no terminating NUL counted); 0 = no room.
  bool clamped = false;           ///< A value was limited.
  bool replaced_by_stop = false;  ///< A value was not finite: a stopl was formatted instead.
};

/// Checks `command` finite (else formats stopl(limits.fallback_stop_deceleration)), clamps it
/// (the twist is scaled by one factor so that both its linear and angular norms are within the
/// limits, keeping its direction; accelerations, time and decelerations are limited to their
/// ranges, a non-positive deceleration becomes the fallback) and writes one '\n'-terminated line
/// into `out` (NUL-terminated when there is room). Never allocates or throws.
FormatResult formatCommand(const Command& command, const CommandLimits& limits,
                           const FormatOptions& options, char* out, std::size_t capacity) noexcept;

/// The command after the checks and clamping formatCommand applies (for logs and tests).
Command limitCommand(const Command& command, const CommandLimits& limits, bool* clamped,
                     bool* replaced_by_stop) noexcept;

/// Convenience for set-up code and tests (allocates).
std::string formatCommandString(const Command& command, const CommandLimits& limits = {},
                                const FormatOptions& options = {});

}  // namespace petmoco::ur
