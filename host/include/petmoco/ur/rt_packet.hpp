// SPDX-License-Identifier: MIT
// UR real-time interface (port 30003) packets: per-version field tables, RobotState, codec.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string_view>

namespace petmoco::ur {

/// Controller software generations, told apart on the wire only by the packet length
/// (UR's Real-Time Client Interface guide, Client_Interface.xlsx). 3.x and 5.x share 1108/1116/1140
/// bytes.
enum class RtVersion : std::uint8_t {
  kUnknown = 0,
  kV1_6,   ///< CB2 <= 1.6: 756 bytes, no robot_mode.
  kV1_7,   ///< CB2 1.7: 764 bytes, + robot_mode.
  kV1_8,   ///< CB2 1.8: 812 bytes, + joint_modes.
  kV3_0,   ///< CB3 3.0-3.1: 1044 bytes, new layout.
  kV3_2,   ///< CB3 3.2-3.4: 1060 bytes, + digital_outputs, program_state.
  kV3_5,   ///< CB3 3.5-3.9 / e-Series 5.0-5.3: 1108 bytes, + elbow position/velocity.
  kV3_10,  ///< CB3 3.10-3.13 / 5.4-5.8: 1116 bytes, + safety_status.
  kV3_14,  ///< CB3 3.14-3.15 / 5.9: 1140 bytes, + 3 reserved.
  kV5_10,  ///< e-Series 5.10+: 1220 bytes, + payload mass, cog, inertia.
};

/// Every known version, oldest first.
inline constexpr std::array<RtVersion, 9> kAllRtVersions = {
    RtVersion::kV1_6, RtVersion::kV1_7,  RtVersion::kV1_8,  RtVersion::kV3_0, RtVersion::kV3_2,
    RtVersion::kV3_5, RtVersion::kV3_10, RtVersion::kV3_14, RtVersion::kV5_10};

/// Largest packet any version sends (5.10).
inline constexpr std::size_t kMaxRtPacketSize = 1220;

/// Byte offsets (from the start of the packet, i.e. including the 4-byte size field) of the fields
/// this library reads and writes; -1 where the version lacks the field.
struct RtLayout {
  RtVersion version = RtVersion::kUnknown;
  std::uint32_t size = 0;
  int time = -1;
  int q_target = -1;
  int qd_target = -1;
  int q_actual = -1;
  int qd_actual = -1;
  int tcp_pose_actual = -1;
  int tcp_speed_actual = -1;
  int tcp_pose_target = -1;
  int tcp_speed_target = -1;
  int digital_input_bits = -1;
  int motor_temperatures = -1;
  int robot_mode = -1;
  int joint_modes = -1;
  int safety_mode = -1;
  int speed_scaling = -1;
  int program_state = -1;
  int safety_status = -1;
};

/// The field table of `version` (an all -1 table for kUnknown).
const RtLayout& rtLayout(RtVersion version) noexcept;
/// The packet size of `version` (0 for kUnknown).
std::uint32_t rtPacketSize(RtVersion version) noexcept;
/// The version with that packet size, kUnknown if none. 1108/1116/1140 map to the CB3 names.
RtVersion rtVersionFromSize(std::uint32_t size) noexcept;
/// True for the CB2 (pre-3.0) layouts.
bool isPre3(RtVersion version) noexcept;
/// "1.6", "1.7", "1.8", "3.0", "3.2", "3.5", "3.10", "3.14", "5.10", "unknown".
std::string_view rtVersionName(RtVersion version) noexcept;
/// Parses the names above, also "3.x" (3.14), "3.1"/"3.3".. (the range each belongs to), "5.9"
/// (3.14 layout) and byte sizes ("1060"). kUnknown when not recognised.
RtVersion parseRtVersion(std::string_view text) noexcept;

/// An enumeration carried as a double that was not finite or not an integer in range.
inline constexpr int kInvalidMode = std::numeric_limits<int>::min();

/// CB3 / e-Series robot_mode values (CB2 numbers differ: see kCb2RobotMode*).
namespace robot_mode {
inline constexpr int kNoController = -1;
inline constexpr int kDisconnected = 0;
inline constexpr int kConfirmSafety = 1;
inline constexpr int kBooting = 2;
inline constexpr int kPowerOff = 3;
inline constexpr int kPowerOn = 4;
inline constexpr int kIdle = 5;
inline constexpr int kBackdrive = 6;
inline constexpr int kRunning = 7;
inline constexpr int kCb2Running = 0;
inline constexpr int kCb2SecurityStopped = 4;
inline constexpr int kCb2EmergencyStopped = 5;
inline constexpr int kCb2NoPower = 7;
}  // namespace robot_mode

/// joint_modes values (all versions that send them).
namespace joint_mode {
inline constexpr int kPowerOff = 239;
inline constexpr int kEmergencyStopped = 240;  ///< READY_FOR_POWER_OFF on 5.1+.
inline constexpr int kViolation = 251;
inline constexpr int kRunning = 253;
inline constexpr int kIdle = 255;
}  // namespace joint_mode

/// safety_mode values (3.0+).
namespace safety_mode {
inline constexpr int kNormal = 1;
inline constexpr int kReduced = 2;
inline constexpr int kProtectiveStop = 3;
inline constexpr int kRecovery = 4;
inline constexpr int kSafeguardStop = 5;
inline constexpr int kSystemEmergencyStop = 6;
inline constexpr int kRobotEmergencyStop = 7;
inline constexpr int kViolation = 8;
inline constexpr int kFault = 9;
}  // namespace safety_mode

/// One decoded real-time packet. Poses are base-frame (x, y, z) in m and a rotation vector
/// (rx, ry, rz) in rad; speeds (vx, vy, vz) m/s and (wx, wy, wz) rad/s. Fields the version lacks
/// keep their defaults and have their `has_` flag false.
struct RobotState {
  RtVersion version = RtVersion::kUnknown;
  double time_s = 0.0;  ///< Controller time since start.
  std::array<double, 6> q_target{};
  std::array<double, 6> qd_target{};
  std::array<double, 6> q_actual{};
  std::array<double, 6> qd_actual{};
  std::array<double, 6> tcp_pose{};          ///< tool_vector_actual (pre-3.0: tool_vector).
  std::array<double, 6> tcp_speed{};         ///< TCP_speed_actual (pre-3.0: TCP_speed).
  std::array<double, 6> tcp_pose_target{};   ///< 3.0+ only.
  std::array<double, 6> tcp_speed_target{};  ///< 3.0+ only.
  std::array<double, 6> motor_temperatures{};
  std::uint64_t digital_input_bits = 0;
  int robot_mode = kInvalidMode;
  std::array<int, 6> joint_modes{kInvalidMode, kInvalidMode, kInvalidMode,
                                 kInvalidMode, kInvalidMode, kInvalidMode};
  int safety_mode = kInvalidMode;
  double speed_scaling = 1.0;
  int program_state = kInvalidMode;
  int safety_status = kInvalidMode;
  /// RTDE runtime_state (program state: 0 stopping, 1 stopped, 2 playing, 3 pausing, 4 paused,
  /// 5 resuming); RTDE only, the real-time interface does not send it.
  int runtime_state = kInvalidMode;

  bool has_tcp_target = false;
  bool has_robot_mode = false;
  bool has_joint_modes = false;
  bool has_safety_mode = false;
  bool has_speed_scaling = false;
  bool has_program_state = false;
  bool has_safety_status = false;
  bool has_runtime_state = false;
};

/// Outcome of decodeRtPacket.
enum class DecodeStatus : std::uint8_t {
  kOk,
  kTooShort,        ///< Fewer than 4 bytes, or fewer than the size field says.
  kSizeMismatch,    ///< The size field is not the number of bytes given.
  kUnknownSize,     ///< The size field names no known version.
  kVersionMismatch  ///< A known size, but not the expected version's.
};

/// Decodes one complete packet (size field included). `expected` = kUnknown accepts every known
/// size. Never throws; `out` is only written on kOk.
DecodeStatus decodeRtPacket(const std::uint8_t* data, std::size_t size, RobotState& out,
                            RtVersion expected = RtVersion::kUnknown) noexcept;

/// Encodes `state` in `version`'s layout into `out` (capacity `capacity`); fields the library does
/// not model are zero. Returns the bytes written, 0 if `capacity` is too small or the version
/// unknown. Modes are written as doubles holding integers, digital_input_bits as a raw BE uint64.
std::size_t encodeRtPacket(const RobotState& state, RtVersion version, std::uint8_t* out,
                           std::size_t capacity) noexcept;

/// Big-endian IEEE-754 double load/store.
double loadBeDouble(const std::uint8_t* p) noexcept;
void storeBeDouble(std::uint8_t* p, double v) noexcept;

/// The nominal controller period of a version (0.008 s; 0.002 s for 5.10, which is e-Series only).
double nominalPeriod(RtVersion version) noexcept;

}  // namespace petmoco::ur
