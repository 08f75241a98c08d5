// SPDX-License-Identifier: MIT
// The RTDE variables of a UR controller (names and types, RTDE guide tables) and the register
// names (input/output int, double and bit registers).
#pragma once

#include <cstddef>
#include <string_view>

#include "petmoco/ur/rtde_protocol.hpp"

namespace petmoco::ur::rtde {

/// Which setup a variable may appear in.
enum class Direction : unsigned char { kOutput, kInput };

/// The type of controller variable `name` in `direction`; false if the controller has none
/// (its setup reply then says NOT_FOUND). Outputs include the input registers (readable back).
bool lookupVariable(std::string_view name, Direction direction, DataType& type) noexcept;

/// General-purpose registers.
enum class RegisterKind : unsigned char { kInt, kDouble, kBit };
inline constexpr std::size_t kNumIntRegisters = 48;     ///< 0..47 (24..47: "upper range")
inline constexpr std::size_t kNumDoubleRegisters = 48;  ///< 0..47
inline constexpr std::size_t kFirstBitRegister = 64;    ///< bit registers 64..127 by name
inline constexpr std::size_t kLastBitRegister = 127;

/// Parses "input_int_register_7", "output_double_register_30", "input_bit_register_70".
/// False for anything else or an index out of range.
bool parseRegisterName(std::string_view name, Direction& direction, RegisterKind& kind,
                       std::size_t& index) noexcept;

}  // namespace petmoco::ur::rtde
