// SPDX-License-Identifier: MIT
// RTDE variable names and types (UR "Real-Time Data Exchange (RTDE) Guide", field tables).
#include "petmoco/ur/rtde_variables.hpp"

#include <array>

namespace petmoco::ur::rtde {
namespace {

struct Var {
  std::string_view name;
  DataType type;
};

constexpr std::array<Var, 45> kOutputs = {{
    {"timestamp", DataType::kDouble},
    {"target_q", DataType::kVector6d},
    {"target_qd", DataType::kVector6d},
    {"target_qdd", DataType::kVector6d},
    {"target_current", DataType::kVector6d},
    {"target_moment", DataType::kVector6d},
    {"actual_q", DataType::kVector6d},
    {"actual_qd", DataType::kVector6d},
    {"actual_current", DataType::kVector6d},
    {"joint_control_output", DataType::kVector6d},
    {"actual_TCP_pose", DataType::kVector6d},
    {"actual_TCP_speed", DataType::kVector6d},
    {"actual_TCP_force", DataType::kVector6d},
    {"target_TCP_pose", DataType::kVector6d},
    {"target_TCP_speed", DataType::kVector6d},
    {"actual_digital_input_bits", DataType::kUint64},
    {"joint_temperatures", DataType::kVector6d},
    {"actual_execution_time", DataType::kDouble},
    {"robot_mode", DataType::kInt32},
    {"joint_mode", DataType::kVector6Int32},
    {"safety_mode", DataType::kInt32},
    {"safety_status", DataType::kInt32},
    {"actual_tool_accelerometer", DataType::kVector3d},
    {"speed_scaling", DataType::kDouble},
    {"target_speed_fraction", DataType::kDouble},
    {"actual_momentum", DataType::kDouble},
    {"actual_main_voltage", DataType::kDouble},
    {"actual_robot_voltage", DataType::kDouble},
    {"actual_robot_current", DataType::kDouble},
    {"actual_joint_voltage", DataType::kVector6d},
    {"actual_digital_output_bits", DataType::kUint64},
    {"runtime_state", DataType::kUint32},
    {"elbow_position", DataType::kVector3d},
    {"elbow_velocity", DataType::kVector3d},
    {"robot_status_bits", DataType::kUint32},
    {"safety_status_bits", DataType::kUint32},
    {"analog_io_types", DataType::kUint32},
    {"standard_analog_input0", DataType::kDouble},
    {"standard_analog_input1", DataType::kDouble},
    {"standard_analog_output0", DataType::kDouble},
    {"standard_analog_output1", DataType::kDouble},
    {"io_current", DataType::kDouble},
    {"output_bit_registers0_to_31", DataType::kUint32},
    {"output_bit_registers32_to_63", DataType::kUint32},
    {"tool_mode", DataType::kUint32},
}};

constexpr std::array<Var, 13> kInputs = {{
    {"speed_slider_mask", DataType::kUint32},
    {"speed_slider_fraction", DataType::kDouble},
    {"standard_digital_output_mask", DataType::kUint8},
    {"configurable_digital_output_mask", DataType::kUint8},
    {"standard_digital_output", DataType::kUint8},
    {"configurable_digital_output", DataType::kUint8},
    {"standard_analog_output_mask", DataType::kUint8},
    {"standard_analog_output_type", DataType::kUint8},
    {"standard_analog_output_0", DataType::kDouble},
    {"standard_analog_output_1", DataType::kDouble},
    {"external_force_torque", DataType::kVector6d},
    {"input_bit_registers0_to_31", DataType::kUint32},
    {"input_bit_registers32_to_63", DataType::kUint32},
}};

bool parseIndex(std::string_view digits, std::size_t& index) noexcept {
  if (digits.empty() || digits.size() > 3) return false;
  if (digits.size() > 1 && digits[0] == '0') return false;
  std::size_t v = 0;
  for (char c : digits) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + static_cast<std::size_t>(c - '0');
  }
  index = v;
  return true;
}

bool startsWith(std::string_view s, std::string_view prefix) noexcept {
  return s.substr(0, prefix.size()) == prefix;
}

}  // namespace

bool parseRegisterName(std::string_view name, Direction& direction, RegisterKind& kind,
                       std::size_t& index) noexcept {
  Direction d;
  if (startsWith(name, "input_")) {
    d = Direction::kInput;
    name.remove_prefix(6);
  } else if (startsWith(name, "output_")) {
    d = Direction::kOutput;
    name.remove_prefix(7);
  } else {
    return false;
  }
  RegisterKind k;
  if (startsWith(name, "int_register_")) {
    k = RegisterKind::kInt;
    name.remove_prefix(13);
  } else if (startsWith(name, "double_register_")) {
    k = RegisterKind::kDouble;
    name.remove_prefix(16);
  } else if (startsWith(name, "bit_register_")) {
    k = RegisterKind::kBit;
    name.remove_prefix(13);
  } else {
    return false;
  }
  std::size_t i = 0;
  if (!parseIndex(name, i)) return false;
  const bool ok = k == RegisterKind::kInt      ? i < kNumIntRegisters
                  : k == RegisterKind::kDouble ? i < kNumDoubleRegisters
                                               : i >= kFirstBitRegister && i <= kLastBitRegister;
  if (!ok) return false;
  direction = d;
  kind = k;
  index = i;
  return true;
}

bool lookupVariable(std::string_view name, Direction direction, DataType& type) noexcept {
  Direction rd;
  RegisterKind rk;
  std::size_t ri;
  if (parseRegisterName(name, rd, rk, ri)) {
    // Input registers are writable by inputs and readable by outputs; output registers only read.
    if (direction == Direction::kInput && rd == Direction::kOutput) return false;
    type = rk == RegisterKind::kInt      ? DataType::kInt32
           : rk == RegisterKind::kDouble ? DataType::kDouble
                                         : DataType::kBool;
    return true;
  }
  if (direction == Direction::kOutput) {
    for (const Var& v : kOutputs) {
      if (v.name == name) {
        type = v.type;
        return true;
      }
    }
    return false;
  }
  for (const Var& v : kInputs) {
    if (v.name == name) {
      type = v.type;
      return true;
    }
  }
  return false;
}

}  // namespace petmoco::ur::rtde
