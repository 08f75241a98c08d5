// SPDX-License-Identifier: MIT
// Test-side builder of RTDE packages straight from the package tables of UR's "Real-Time Data
// Exchange (RTDE) Guide" (protocol version 2). Deliberately shares no code with petmoco::ur: its
// own big-endian writer, its own package layouts and type sizes.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

namespace petmoco::test::rtde_ref {

/// Package type letters of the guide.
inline constexpr std::uint8_t kV = 'V', kv = 'v', kM = 'M', kU = 'U', kO = 'O', kI = 'I', kS = 'S',
                              kP = 'P';

/// Appends big-endian values; finish() writes the uint16 size (header included) in front.
class Package {
 public:
  explicit Package(std::uint8_t type) : bytes_{0, 0, type} {}
  Package& u8(std::uint8_t v) {
    bytes_.push_back(v);
    return *this;
  }
  Package& u16(std::uint16_t v) {
    return u8(static_cast<std::uint8_t>(v >> 8)).u8(static_cast<std::uint8_t>(v & 0xFF));
  }
  Package& u32(std::uint32_t v) {
    for (int s = 24; s >= 0; s -= 8) u8(static_cast<std::uint8_t>(v >> s));
    return *this;
  }
  Package& u64(std::uint64_t v) {
    for (int s = 56; s >= 0; s -= 8) u8(static_cast<std::uint8_t>(v >> s));
    return *this;
  }
  Package& i32(std::int32_t v) { return u32(static_cast<std::uint32_t>(v)); }
  Package& f64(double v) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, 8);
    return u64(bits);
  }
  Package& text(std::string_view s) {
    for (char c : s) u8(static_cast<std::uint8_t>(c));
    return *this;
  }
  std::vector<std::uint8_t> finish() const {
    std::vector<std::uint8_t> out = bytes_;
    out[0] = static_cast<std::uint8_t>(out.size() >> 8);
    out[1] = static_cast<std::uint8_t>(out.size() & 0xFF);
    return out;
  }

 private:
  std::vector<std::uint8_t> bytes_;
};

// RTDE_REQUEST_PROTOCOL_VERSION: uint16 protocol_version; reply uint8 accepted.
inline std::vector<std::uint8_t> requestProtocolVersion(std::uint16_t v) {
  return Package(kV).u16(v).finish();
}
inline std::vector<std::uint8_t> acceptReply(std::uint8_t type, bool ok) {
  return Package(type).u8(ok ? 1 : 0).finish();
}
// RTDE_GET_URCONTROL_VERSION: empty; reply uint32 major, minor, bugfix, build.
inline std::vector<std::uint8_t> getUrControlVersion() { return Package(kv).finish(); }
inline std::vector<std::uint8_t> urControlVersion(std::uint32_t major, std::uint32_t minor,
                                                  std::uint32_t bugfix, std::uint32_t build) {
  return Package(kv).u32(major).u32(minor).u32(bugfix).u32(build).finish();
}
// RTDE_TEXT_MESSAGE (v2): uint8 message_length, message, uint8 source_length, source,
// uint8 warning_level.
inline std::vector<std::uint8_t> textMessage(std::string_view msg, std::string_view src,
                                             std::uint8_t level) {
  return Package(kM)
      .u8(static_cast<std::uint8_t>(msg.size()))
      .text(msg)
      .u8(static_cast<std::uint8_t>(src.size()))
      .text(src)
      .u8(level)
      .finish();
}
// RTDE_CONTROL_PACKAGE_SETUP_OUTPUTS (v2): double output_frequency, string variable_names;
// reply uint8 output_recipe_id, string variable_types.
inline std::vector<std::uint8_t> setupOutputs(double hz, std::string_view names) {
  return Package(kO).f64(hz).text(names).finish();
}
inline std::vector<std::uint8_t> setupReply(std::uint8_t type, std::uint8_t id,
                                            std::string_view types) {
  return Package(type).u8(id).text(types).finish();
}
// RTDE_CONTROL_PACKAGE_SETUP_INPUTS: string variable_names; reply uint8 input_recipe_id, types.
inline std::vector<std::uint8_t> setupInputs(std::string_view names) {
  return Package(kI).text(names).finish();
}
// RTDE_CONTROL_PACKAGE_START / PAUSE: empty; reply uint8 accepted.
inline std::vector<std::uint8_t> start() { return Package(kS).finish(); }
inline std::vector<std::uint8_t> pause() { return Package(kP).finish(); }

}  // namespace petmoco::test::rtde_ref
