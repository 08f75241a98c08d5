// SPDX-License-Identifier: MIT
// The URScript program petmoco runs on the controller for RTDE control: it reads speedl/stopl/
// stopj commands from input registers every control cycle (as ur_rtde's control script does),
// and the mapping of ur::Command onto those registers.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "petmoco/ur/command.hpp"

namespace petmoco::ur::rtde {

/// The registers of the control program (the "upper range" 24..47, which fieldbus adapters do not
/// claim; fixed, because they are written into the program text).
namespace control_register {
inline constexpr int kCommand = 24;       ///< input_int_register: ControlCommand
inline constexpr int kSequence = 25;      ///< input_int_register: +1 per command; watchdog variable
inline constexpr int kTwist = 24;         ///< input_double_register 24..29: vx vy vz wx wy wz
inline constexpr int kAcceleration = 30;  ///< input_double_register: a (m/s^2, rad/s^2)
inline constexpr int kTime = 31;          ///< input_double_register: speedl t (s)
inline constexpr int kAngularAcceleration = 32;  ///< input_double_register: speedl aRot
inline constexpr int kAcknowledge = 24;  ///< output_int_register: last sequence the program saw
}  // namespace control_register

/// The command register's values.
enum class ControlCommand : std::int32_t { kNone = 0, kSpeedL = 1, kStopL = 2, kStopJ = 3 };

/// The input recipe of the control program, in field order:
/// input_int_register_24, input_int_register_25, input_double_register_24 ... _32.
std::string_view controlInputRecipe() noexcept;
inline constexpr std::size_t kControlInputFields = 11;

/// The register values of one command (already limited: see limitCommand).
struct ControlRegisters {
  ControlCommand command = ControlCommand::kNone;
  std::int32_t sequence = 0;
  double twist[6] = {0, 0, 0, 0, 0, 0};
  double acceleration = 0.0;
  double time_s = 0.0;
  double angular_acceleration = 0.0;
};

/// Limits `command` exactly as formatCommand does (finite, twist scaled, accelerations and t
/// bounded, non-finite -> stopl(fallback)) and writes its registers. Never allocates or throws.
ControlRegisters toControlRegisters(const Command& command, const CommandLimits& limits,
                                    std::int32_t sequence, bool* clamped,
                                    bool* replaced_by_stop) noexcept;

/// The program text (URScript, def ... end, '\n'-terminated lines). `watchdog_hz`: the RTDE
/// watchdog on input_int_register_25 (no update for 1/watchdog_hz -> the program stops);
/// `steptime_s`: the controller period (0.008 CB3, 0.002 e-Series).
std::string formatControlScript(double watchdog_hz, double steptime_s);

/// Recognises a program produced by formatControlScript (byte for byte, apart from '\r' and
/// trailing blanks) and returns its two parameters. False for any other text.
bool parseControlScript(std::string_view text, double& watchdog_hz, double& steptime_s);

}  // namespace petmoco::ur::rtde
