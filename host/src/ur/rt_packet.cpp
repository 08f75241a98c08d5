// SPDX-License-Identifier: MIT
// UR real-time packet field tables (from UR's Client_Interface.xlsx, as docs/ur.md lists them) and
// the codec.
#include "petmoco/ur/rt_packet.hpp"

#include <cmath>
#include <cstring>

#include "petmoco/proto/bytes.hpp"

namespace petmoco::ur {
namespace {

// Pre-3.0 (CB2): bytes 4-395 as 3.x; tool_vector @588, TCP_speed @636, robot_mode @756 (1.7+),
// joint_modes @764 (1.8+); no target pose, no safety mode.
constexpr RtLayout makePre3(RtVersion v, std::uint32_t size) {
  RtLayout l{};
  l.version = v;
  l.size = size;
  l.time = 4;
  l.q_target = 12;
  l.qd_target = 60;
  l.q_actual = 252;
  l.qd_actual = 300;
  l.tcp_pose_actual = 588;
  l.tcp_speed_actual = 636;
  l.digital_input_bits = 684;
  l.motor_temperatures = 692;
  l.robot_mode = size >= 764 ? 756 : -1;
  l.joint_modes = size >= 812 ? 764 : -1;
  return l;
}

// 3.0+ (CB3, e-Series): strict prefix extension, the size decides the optional tail.
constexpr RtLayout make3(RtVersion v, std::uint32_t size) {
  RtLayout l{};
  l.version = v;
  l.size = size;
  l.time = 4;
  l.q_target = 12;
  l.qd_target = 60;
  l.q_actual = 252;
  l.qd_actual = 300;
  l.tcp_pose_actual = 444;
  l.tcp_speed_actual = 492;
  l.tcp_pose_target = 588;
  l.tcp_speed_target = 636;
  l.digital_input_bits = 684;
  l.motor_temperatures = 692;
  l.robot_mode = 756;
  l.joint_modes = 764;
  l.safety_mode = 812;
  l.speed_scaling = 940;
  l.program_state = size >= 1060 ? 1052 : -1;
  l.safety_status = size >= 1116 ? 1108 : -1;
  return l;
}

constexpr RtLayout kUnknownLayout{};
constexpr std::array<RtLayout, 9> kLayouts = {
    makePre3(RtVersion::kV1_6, 756), makePre3(RtVersion::kV1_7, 764),
    makePre3(RtVersion::kV1_8, 812), make3(RtVersion::kV3_0, 1044),
    make3(RtVersion::kV3_2, 1060),   make3(RtVersion::kV3_5, 1108),
    make3(RtVersion::kV3_10, 1116),  make3(RtVersion::kV3_14, 1140),
    make3(RtVersion::kV5_10, 1220)};

void load6(const std::uint8_t* p, int off, std::array<double, 6>& out) noexcept {
  for (std::size_t i = 0; i < 6; ++i) out[i] = loadBeDouble(p + off + 8 * i);
}
void store6(std::uint8_t* p, int off, const std::array<double, 6>& v) noexcept {
  for (std::size_t i = 0; i < 6; ++i) storeBeDouble(p + off + 8 * i, v[i]);
}
int toMode(double v) noexcept {
  if (!std::isfinite(v) || std::fabs(v) > 1.0e6) return kInvalidMode;
  const double r = std::round(v);
  if (std::fabs(r - v) > 1.0e-3) return kInvalidMode;
  return static_cast<int>(r);
}
double fromMode(int m) noexcept { return m == kInvalidMode ? 0.0 : static_cast<double>(m); }
std::uint64_t loadBe64(const std::uint8_t* p) noexcept {
  return (static_cast<std::uint64_t>(proto::loadBe32(p)) << 32) | proto::loadBe32(p + 4);
}
void storeBe64(std::uint8_t* p, std::uint64_t v) noexcept {
  proto::storeBe32(p, static_cast<std::uint32_t>(v >> 32));
  proto::storeBe32(p + 4, static_cast<std::uint32_t>(v));
}

}  // namespace

double loadBeDouble(const std::uint8_t* p) noexcept {
  const std::uint64_t bits = loadBe64(p);
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

void storeBeDouble(std::uint8_t* p, double v) noexcept {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  storeBe64(p, bits);
}

const RtLayout& rtLayout(RtVersion version) noexcept {
  for (const RtLayout& l : kLayouts) {
    if (l.version == version) return l;
  }
  return kUnknownLayout;
}

std::uint32_t rtPacketSize(RtVersion version) noexcept { return rtLayout(version).size; }

RtVersion rtVersionFromSize(std::uint32_t size) noexcept {
  for (const RtLayout& l : kLayouts) {
    if (l.size == size) return l.version;
  }
  return RtVersion::kUnknown;
}

bool isPre3(RtVersion version) noexcept {
  return version == RtVersion::kV1_6 || version == RtVersion::kV1_7 || version == RtVersion::kV1_8;
}

std::string_view rtVersionName(RtVersion version) noexcept {
  switch (version) {
    case RtVersion::kV1_6:
      return "1.6";
    case RtVersion::kV1_7:
      return "1.7";
    case RtVersion::kV1_8:
      return "1.8";
    case RtVersion::kV3_0:
      return "3.0";
    case RtVersion::kV3_2:
      return "3.2";
    case RtVersion::kV3_5:
      return "3.5";
    case RtVersion::kV3_10:
      return "3.10";
    case RtVersion::kV3_14:
      return "3.14";
    case RtVersion::kV5_10:
      return "5.10";
    case RtVersion::kUnknown:
      break;
  }
  return "unknown";
}

RtVersion parseRtVersion(std::string_view t) noexcept {
  struct Alias {
    std::string_view name;
    RtVersion version;
  };
  static constexpr Alias kAliases[] = {
      {"1.6", RtVersion::kV1_6},   {"1.5", RtVersion::kV1_6},   {"756", RtVersion::kV1_6},
      {"1.7", RtVersion::kV1_7},   {"764", RtVersion::kV1_7},   {"1.8", RtVersion::kV1_8},
      {"812", RtVersion::kV1_8},   {"3.0", RtVersion::kV3_0},   {"3.1", RtVersion::kV3_0},
      {"1044", RtVersion::kV3_0},  {"3.2", RtVersion::kV3_2},   {"3.3", RtVersion::kV3_2},
      {"3.4", RtVersion::kV3_2},   {"1060", RtVersion::kV3_2},  {"3.5", RtVersion::kV3_5},
      {"3.6", RtVersion::kV3_5},   {"3.7", RtVersion::kV3_5},   {"3.8", RtVersion::kV3_5},
      {"3.9", RtVersion::kV3_5},   {"5.0", RtVersion::kV3_5},   {"5.1", RtVersion::kV3_5},
      {"5.2", RtVersion::kV3_5},   {"5.3", RtVersion::kV3_5},   {"1108", RtVersion::kV3_5},
      {"3.10", RtVersion::kV3_10}, {"3.11", RtVersion::kV3_10}, {"3.12", RtVersion::kV3_10},
      {"3.13", RtVersion::kV3_10}, {"5.4", RtVersion::kV3_10},  {"5.5", RtVersion::kV3_10},
      {"5.6", RtVersion::kV3_10},  {"5.7", RtVersion::kV3_10},  {"5.8", RtVersion::kV3_10},
      {"1116", RtVersion::kV3_10}, {"3.14", RtVersion::kV3_14}, {"3.15", RtVersion::kV3_14},
      {"3.x", RtVersion::kV3_14},  {"5.9", RtVersion::kV3_14},  {"1140", RtVersion::kV3_14},
      {"5.10", RtVersion::kV5_10}, {"5.x", RtVersion::kV5_10},  {"1220", RtVersion::kV5_10}};
  for (const Alias& a : kAliases) {
    if (a.name == t) return a.version;
  }
  return RtVersion::kUnknown;
}

double nominalPeriod(RtVersion version) noexcept {
  return version == RtVersion::kV5_10 ? 0.002 : 0.008;
}

DecodeStatus decodeRtPacket(const std::uint8_t* p, std::size_t n, RobotState& out,
                            RtVersion expected) noexcept {
  if (p == nullptr || n < 4) return DecodeStatus::kTooShort;
  const std::uint32_t size = proto::loadBe32(p);
  const RtVersion v = rtVersionFromSize(size);
  if (v == RtVersion::kUnknown) return DecodeStatus::kUnknownSize;
  if (n < size) return DecodeStatus::kTooShort;
  if (n != size) return DecodeStatus::kSizeMismatch;
  if (expected != RtVersion::kUnknown && rtPacketSize(expected) != size) {
    return DecodeStatus::kVersionMismatch;
  }
  const RtLayout& l = rtLayout(v);
  RobotState s{};
  s.version = v;
  s.time_s = loadBeDouble(p + l.time);
  load6(p, l.q_target, s.q_target);
  load6(p, l.qd_target, s.qd_target);
  load6(p, l.q_actual, s.q_actual);
  load6(p, l.qd_actual, s.qd_actual);
  load6(p, l.tcp_pose_actual, s.tcp_pose);
  load6(p, l.tcp_speed_actual, s.tcp_speed);
  load6(p, l.motor_temperatures, s.motor_temperatures);
  s.digital_input_bits = loadBe64(p + l.digital_input_bits);
  if (l.tcp_pose_target >= 0) {
    load6(p, l.tcp_pose_target, s.tcp_pose_target);
    load6(p, l.tcp_speed_target, s.tcp_speed_target);
    s.has_tcp_target = true;
  }
  if (l.robot_mode >= 0) {
    s.robot_mode = toMode(loadBeDouble(p + l.robot_mode));
    s.has_robot_mode = true;
  }
  if (l.joint_modes >= 0) {
    for (std::size_t i = 0; i < 6; ++i) {
      s.joint_modes[i] = toMode(loadBeDouble(p + l.joint_modes + 8 * i));
    }
    s.has_joint_modes = true;
  }
  if (l.safety_mode >= 0) {
    s.safety_mode = toMode(loadBeDouble(p + l.safety_mode));
    s.has_safety_mode = true;
  }
  if (l.speed_scaling >= 0) {
    s.speed_scaling = loadBeDouble(p + l.speed_scaling);
    s.has_speed_scaling = true;
  }
  if (l.program_state >= 0) {
    s.program_state = toMode(loadBeDouble(p + l.program_state));
    s.has_program_state = true;
  }
  if (l.safety_status >= 0) {
    s.safety_status = toMode(loadBeDouble(p + l.safety_status));
    s.has_safety_status = true;
  }
  out = s;
  return DecodeStatus::kOk;
}

std::size_t encodeRtPacket(const RobotState& s, RtVersion version, std::uint8_t* out,
                           std::size_t capacity) noexcept {
  const RtLayout& l = rtLayout(version);
  if (l.size == 0 || out == nullptr || capacity < l.size) return 0;
  std::memset(out, 0, l.size);
  proto::storeBe32(out, l.size);
  storeBeDouble(out + l.time, s.time_s);
  store6(out, l.q_target, s.q_target);
  store6(out, l.qd_target, s.qd_target);
  store6(out, l.q_actual, s.q_actual);
  store6(out, l.qd_actual, s.qd_actual);
  store6(out, l.tcp_pose_actual, s.tcp_pose);
  store6(out, l.tcp_speed_actual, s.tcp_speed);
  store6(out, l.motor_temperatures, s.motor_temperatures);
  storeBe64(out + l.digital_input_bits, s.digital_input_bits);
  if (l.tcp_pose_target >= 0) {
    store6(out, l.tcp_pose_target, s.tcp_pose_target);
    store6(out, l.tcp_speed_target, s.tcp_speed_target);
  }
  if (l.robot_mode >= 0) storeBeDouble(out + l.robot_mode, fromMode(s.robot_mode));
  if (l.joint_modes >= 0) {
    for (std::size_t i = 0; i < 6; ++i) {
      storeBeDouble(out + l.joint_modes + 8 * i, fromMode(s.joint_modes[i]));
    }
  }
  if (l.safety_mode >= 0) storeBeDouble(out + l.safety_mode, fromMode(s.safety_mode));
  if (l.speed_scaling >= 0) storeBeDouble(out + l.speed_scaling, s.speed_scaling);
  if (l.program_state >= 0) storeBeDouble(out + l.program_state, fromMode(s.program_state));
  if (l.safety_status >= 0) storeBeDouble(out + l.safety_status, fromMode(s.safety_status));
  return l.size;
}

}  // namespace petmoco::ur
