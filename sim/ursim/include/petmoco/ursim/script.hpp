// SPDX-License-Identifier: MIT
// The URScript subset the simulator executes: speedl, stopl, speedj, stopj (one statement a line).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace petmoco::ursim {

enum class ScriptKind : std::uint8_t {
  kSpeedL,
  kStopL,
  kSpeedJ,
  kStopJ,
  kMoveJ,     ///< movej(q, a=1.4, v=1.05, t=0, r=0) with a joint vector (no pose, no blending)
  kPowerOn,   ///< bare "power on" (sawUniversalRobot sends it on 30003)
  kPowerOff,  ///< bare "power off"
  kUnlockProtectiveStop,  ///< bare "set unlock protective stop"
  kEmpty                  ///< blank line or comment
};

struct ScriptCommand {
  ScriptKind kind = ScriptKind::kEmpty;
  std::array<double, 6> vector{};  ///< speedl twist / speedj joint speeds
  double a = 0.0;                  ///< acceleration (stop: deceleration)
  double t = 0.0;                  ///< time argument, 0 when absent
  double a_rot = 0.0;              ///< speedl/stopl aRot, 0 when absent (= a)
  double v = 0.0;                  ///< movej speed of the leading joint
  bool has_t = false;
};

/// Parses one line. Accepts positional and keyword arguments (xd=, qd=, a=, t=, aRot=), spaces,
/// a trailing '\r'. On failure returns false and sets `error` to why.
bool parseScriptLine(std::string_view line, ScriptCommand& out, std::string& error);

}  // namespace petmoco::ursim
