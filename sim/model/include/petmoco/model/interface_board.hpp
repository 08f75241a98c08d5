// SPDX-License-Identifier: MIT
// The interface board on the FPGA1394's companion headers, a build choice of the firmware
// (docs/board_top.md, "Interface board"): petmoco's 8-channel board, or a dVRK QLA. The variants
// share the core; they differ in the channel count, the hardware version the board answers, the
// DIGIN layout and the real-time block and write layouts that follow from the channel count.
#pragma once

#include <cstdint>
#include <string>

#include "petmoco/proto/registers.hpp"

namespace petmoco::model {

enum class InterfaceBoard : std::uint8_t {
  kEightChannel,  ///< petmoco's 8-channel board: "DQLA", 8 channels (board_core NumEnc = 8)
  kQla,           ///< a dVRK QLA: "QLA1", 4 channels, home/limit switches (NumEnc = 4)
};

/// "8ch" / "qla".
const char* interfaceBoardName(InterfaceBoard board) noexcept;
/// Parses "8ch" or "qla"; false otherwise.
bool parseInterfaceBoard(const std::string& text, InterfaceBoard& out) noexcept;

/// Encoder channels of the variant (STATUS [31:28]).
constexpr int numChannels(InterfaceBoard board) noexcept {
  return board == InterfaceBoard::kQla ? 4 : 8;
}
/// VERSION (board register 4): "QLA1" or "DQLA".
constexpr std::uint32_t hardwareVersion(InterfaceBoard board) noexcept {
  return board == InterfaceBoard::kQla ? proto::kHardwareVersionQla1 : proto::kHardwareVersionDqla;
}

/// The QLA's home and limit switch lines as the core's sw_i sees them: bits [3:0] home,
/// [7:4] positive limit, [11:8] negative limit (bit k of each = axis k + 1).
inline constexpr std::uint16_t kSwitchMask = 0x0FFF;

/// DIGIN before its two-flop synchronizer, from the raw lines (bit k = channel k + 1) and, QLA,
/// the switches: 8-channel [31:24] A, [23:16] B, [15:8] I, [7:0] 0; QLA as the Rev 7 QLA:
/// [27:24] A, [23:20] B, [19:16] I of channels 1-4, [15:12] 0 (no DOUT), [11:0] the switches.
constexpr std::uint32_t diginOf(InterfaceBoard board, std::uint32_t a, std::uint32_t b,
                                std::uint32_t index, std::uint16_t switches) noexcept {
  if (board == InterfaceBoard::kQla) {
    return (a & 0xFu) << 24 | (b & 0xFu) << 20 | (index & 0xFu) << 16 |
           (static_cast<std::uint32_t>(switches) & kSwitchMask);
  }
  return (a & 0xFFu) << 24 | (b & 0xFFu) << 16 | (index & 0xFFu) << 8;
}

}  // namespace petmoco::model
