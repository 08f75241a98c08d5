// SPDX-License-Identifier: MIT
// The controller's general-purpose registers as RTDE and URScript see them, the RTDE watchdog,
// and the state of the resident control program (petmoco's RTDE control script).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "petmoco/ur/rtde_variables.hpp"

namespace petmoco::ursim {

/// One write of an RTDE input package to a register (int registers carry int32 values).
struct RegisterWrite {
  ur::rtde::RegisterKind kind = ur::rtde::RegisterKind::kInt;
  std::uint8_t index = 0;
  double value = 0.0;
};

/// Input and output registers; bit registers are indexed by their names' numbers (64..127).
struct RtdeRegisters {
  static constexpr double kNever = -std::numeric_limits<double>::infinity();
  std::array<std::int32_t, ur::rtde::kNumIntRegisters> input_int{};
  std::array<double, ur::rtde::kNumDoubleRegisters> input_double{};
  std::array<bool, ur::rtde::kLastBitRegister + 1> input_bit{};
  std::array<std::int32_t, ur::rtde::kNumIntRegisters> output_int{};
  std::array<double, ur::rtde::kNumDoubleRegisters> output_double{};
  std::array<bool, ur::rtde::kLastBitRegister + 1> output_bit{};
  /// Controller time of the last write of each input register (kNever before the first).
  std::array<double, ur::rtde::kNumIntRegisters> input_int_time;
  std::array<double, ur::rtde::kNumDoubleRegisters> input_double_time;
  std::array<double, ur::rtde::kLastBitRegister + 1> input_bit_time;

  RtdeRegisters() noexcept {
    input_int_time.fill(kNever);
    input_double_time.fill(kNever);
    input_bit_time.fill(kNever);
  }
  /// Applies `w` at controller time `t` (out-of-range indices are ignored).
  void apply(const RegisterWrite& w, double t) noexcept;
  /// Time of the last write of an input register.
  double lastWrite(ur::rtde::RegisterKind kind, std::size_t index) const noexcept;
};

/// rtde_set_watchdog(variable, min_frequency, action) for a register variable.
struct RtdeWatchdog {
  enum class Action : std::uint8_t { kIgnore, kPause, kStop };
  bool armed = false;
  ur::rtde::RegisterKind kind = ur::rtde::RegisterKind::kInt;
  std::size_t index = 0;
  double min_frequency_hz = 0.0;
  Action action = Action::kStop;
  double armed_at_s = 0.0;
};

/// The resident control program's state (rtde_program.hpp: registers 24..32, acknowledge in
/// output_int_register_24).
struct ControlProgramState {
  bool running = false;
  double steptime_s = 0.008;
  std::int32_t last_sequence = 0;
  double age_s = 0.0;
  std::uint64_t cycles = 0;
};

}  // namespace petmoco::ursim
