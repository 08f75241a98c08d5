// SPDX-License-Identifier: MIT
// Test-side builder of real-time packets straight from UR's Client_Interface.xlsx tables.
// Deliberately shares no code with petmoco::ur: its own byte order code and its own field table.
#pragma once

#include <cstdint>
#include <cstring>
#include <string_view>
#include <vector>

namespace petmoco::test {

/// Packet sizes of the reference table 1.3, oldest first.
inline constexpr std::uint32_t kSizes[] = {756, 764, 812, 1044, 1060, 1108, 1116, 1140, 1220};

struct RefField {
  const char* name;
  int offset;  // bytes from the packet start
  int count;   // doubles
};

// Reference 1.4 (3.0+), byte offsets as the table gives them.
inline constexpr RefField k3Fields[] = {
    {"time", 4, 1},
    {"q_target", 12, 6},
    {"qd_target", 60, 6},
    {"qdd_target", 108, 6},
    {"I_target", 156, 6},
    {"M_target", 204, 6},
    {"q_actual", 252, 6},
    {"qd_actual", 300, 6},
    {"I_actual", 348, 6},
    {"I_control", 396, 6},
    {"tool_vector_actual", 444, 6},
    {"TCP_speed_actual", 492, 6},
    {"TCP_force", 540, 6},
    {"tool_vector_target", 588, 6},
    {"TCP_speed_target", 636, 6},
    /* digital_input_bits @684 is a uint64 */ {"motor_temperatures", 692, 6},
    {"controller_timer", 740, 1},
    {"test_value", 748, 1},
    {"robot_mode", 756, 1},
    {"joint_modes", 764, 6},
    {"safety_mode", 812, 1},
    {"tool_accelerometer", 868, 3},
    {"speed_scaling", 940, 1},
    {"linear_momentum_norm", 948, 1},
    {"V_main_robot_I", 972, 3},
    {"V_actual", 996, 6},
    {"digital_outputs", 1044, 1},
    {"program_state", 1052, 1},
    {"elbow_position", 1060, 3},
    {"elbow_velocity", 1084, 3},
    {"safety_status", 1108, 1},
    {"payload_mass", 1140, 1},
    {"payload_cog", 1148, 3},
    {"payload_inertia", 1172, 6}};

// Reference 1.5 (pre-3.0).
inline constexpr RefField kPre3Fields[] = {{"time", 4, 1},
                                           {"q_target", 12, 6},
                                           {"qd_target", 60, 6},
                                           {"qdd_target", 108, 6},
                                           {"I_target", 156, 6},
                                           {"M_target", 204, 6},
                                           {"q_actual", 252, 6},
                                           {"qd_actual", 300, 6},
                                           {"I_actual", 348, 6},
                                           {"tool_accelerometer", 396, 3},
                                           {"TCP_force", 540, 6},
                                           {"tool_vector", 588, 6},
                                           {"TCP_speed", 636, 6},
                                           {"motor_temperatures", 692, 6},
                                           {"controller_timer", 740, 1},
                                           {"test_value", 748, 1},
                                           {"robot_mode", 756, 1},
                                           {"joint_modes", 764, 6}};

/// A zeroed packet of `size` bytes with the size field set (big-endian int32).
inline std::vector<std::uint8_t> blank(std::uint32_t size) {
  std::vector<std::uint8_t> p(size, 0);
  p[0] = static_cast<std::uint8_t>(size >> 24);
  p[1] = static_cast<std::uint8_t>(size >> 16);
  p[2] = static_cast<std::uint8_t>(size >> 8);
  p[3] = static_cast<std::uint8_t>(size);
  return p;
}

/// Writes `v` as a big-endian IEEE-754 double at byte `offset` (most significant byte first).
inline void putDouble(std::vector<std::uint8_t>& p, int offset, double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, 8);
  for (int i = 0; i < 8; ++i) {
    p[static_cast<std::size_t>(offset + i)] = static_cast<std::uint8_t>(bits >> (56 - 8 * i));
  }
}

inline void putU64(std::vector<std::uint8_t>& p, int offset, std::uint64_t bits) {
  for (int i = 0; i < 8; ++i) {
    p[static_cast<std::size_t>(offset + i)] = static_cast<std::uint8_t>(bits >> (56 - 8 * i));
  }
}

inline double getDouble(const std::uint8_t* p, int offset) {
  std::uint64_t bits = 0;
  for (int i = 0; i < 8; ++i) bits = (bits << 8) | p[offset + i];
  double v;
  std::memcpy(&v, &bits, 8);
  return v;
}

/// The value the builder stores in element `e` of field number `f` (distinct everywhere).
inline double fieldValue(int f, int e) { return 100.0 * (f + 1) + e + 0.125; }

/// A packet of `size` whose every field the reference lists for that size holds fieldValue(),
/// except the enumerations, which hold small integers: robot_mode 7, joint_modes 253, safety 3,
/// program_state 2, safety_status 3; time = `time_s`; digital_input_bits = 0x5.
inline std::vector<std::uint8_t> build(std::uint32_t size, double time_s) {
  std::vector<std::uint8_t> p = blank(size);
  const bool pre3 = size < 1044;
  const RefField* fields = pre3 ? kPre3Fields : k3Fields;
  const int n = pre3 ? static_cast<int>(sizeof kPre3Fields / sizeof kPre3Fields[0])
                     : static_cast<int>(sizeof k3Fields / sizeof k3Fields[0]);
  for (int f = 0; f < n; ++f) {
    const RefField& fd = fields[f];
    for (int e = 0; e < fd.count; ++e) {
      const int off = fd.offset + 8 * e;
      if (off + 8 > static_cast<int>(size)) continue;
      double v = fieldValue(f, e);
      const std::string_view name = fd.name;
      if (name == "time") v = time_s;
      if (name == "robot_mode") v = pre3 ? 0.0 : 7.0;
      if (name == "joint_modes") v = 253.0;
      if (name == "safety_mode") v = 3.0;
      if (name == "program_state") v = 2.0;
      if (name == "safety_status") v = 3.0;
      putDouble(p, off, v);
    }
  }
  putU64(p, 684, 0x5);
  return p;
}

/// Field number of `name` in the table for `size` (-1 if absent).
inline int fieldIndex(std::uint32_t size, std::string_view name) {
  const bool pre3 = size < 1044;
  const RefField* fields = pre3 ? kPre3Fields : k3Fields;
  const int n = pre3 ? static_cast<int>(sizeof kPre3Fields / sizeof kPre3Fields[0])
                     : static_cast<int>(sizeof k3Fields / sizeof k3Fields[0]);
  for (int f = 0; f < n; ++f) {
    if (name == fields[f].name) return f;
  }
  return -1;
}

}  // namespace petmoco::test
