// SPDX-License-Identifier: MIT
// The board's register map (dVRK FPGA1394 Rev 7 address scheme, 8 encoder channels), shared by the
// host library, the capture tools and the firmware reference model.
#pragma once

#include <cstdint>

namespace petmoco::proto {

// Address scheme of the 16 low bits of a 1394 offset: [15:12] space, [11:8] 0, [7:4] channel
// (0 = board registers, 1..8 = encoder channel), [3:0] register.
inline constexpr std::uint16_t kSpaceMask = 0xF000;
inline constexpr std::uint16_t kSpaceMain = 0x0000;  ///< board and channel registers, RT block at 0
inline constexpr std::uint16_t kSpaceHub = 0x1000;
inline constexpr std::uint16_t kSpaceEthDebug = 0x4000;

inline constexpr int kNumEncoders = 8;

/// The board's system clock (from the 1394 PHY): every tick field of the protocol (the block
/// timestamp, the extra data's receive and total time, the edge-timing fields) counts it.
inline constexpr double kSysclkHz = 49.152e6;
inline constexpr double kSysclkPeriodS = 1.0 / kSysclkHz;

/// Board registers (channel 0).
namespace board_reg {
inline constexpr std::uint16_t kStatus = 0;
inline constexpr std::uint16_t kPhyCtrl = 1;
inline constexpr std::uint16_t kPhyData = 2;
inline constexpr std::uint16_t kTimeout = 3;  ///< watchdog period, 5.208 us ticks
inline constexpr std::uint16_t kVersion = 4;  ///< hardware version, reads "DQLA"
inline constexpr std::uint16_t kTempSns = 5;
inline constexpr std::uint16_t kDigOut = 6;
inline constexpr std::uint16_t kFVersion = 7;  ///< firmware version, reads 7
inline constexpr std::uint16_t kDigIn = 10;
inline constexpr std::uint16_t kIpAddr = 11;
inline constexpr std::uint16_t kEthRes = 12;
inline constexpr std::uint16_t kDebug = 15;
}  // namespace board_reg

/// Per-channel encoder registers (offset in [3:0], channel 1..8 in [7:4]).
namespace enc_reg {
inline constexpr std::uint16_t kLoad = 4;          ///< ENC_LOAD: preload value [23:0]
inline constexpr std::uint16_t kData = 5;          ///< ENC_DATA: {7'0, overflow, count[23:0]}
inline constexpr std::uint16_t kPeriod = 6;        ///< PERIOD: sum of the last four quarter cycles
inline constexpr std::uint16_t kQtr1 = 7;          ///< QTR1: newest quarter cycle
inline constexpr std::uint16_t kQtr5 = 9;          ///< QTR5: quarter cycle four edges earlier
inline constexpr std::uint16_t kRun = 10;          ///< RUN: time since the last edge
inline constexpr std::uint16_t kIndexLatch = 11;   ///< INDEX_LATCH (petmoco)
inline constexpr std::uint16_t kIndexStatus = 12;  ///< INDEX_STATUS (petmoco)
}  // namespace enc_reg

/// Address of register `reg` of channel `channel` (1..8) in the main space.
constexpr std::uint16_t channelAddress(int channel, std::uint16_t reg) {
  return static_cast<std::uint16_t>(kSpaceMain | ((channel & 0xF) << 4) | (reg & 0xF));
}

inline constexpr std::uint32_t kEncMidRange = 0x800000;  ///< count reset and preload reset value
inline constexpr std::uint32_t kHardwareVersionQla1 = 0x514C4131;  ///< "QLA1"
inline constexpr std::uint32_t kHardwareVersionDqla = 0x44514C41;  ///< "DQLA"
inline constexpr std::uint32_t kFirmwareVersion = 7;

// Further address spaces ([15:12]) of the dVRK scheme.
inline constexpr std::uint16_t kSpacePromM25P16 = 0x2000;
inline constexpr std::uint16_t kSpacePromQla = 0x3000;
inline constexpr std::uint16_t kSpaceFwDebug = 0x5000;
inline constexpr std::uint16_t kSpaceDallas = 0x6000;
inline constexpr std::uint16_t kSpaceDataBuffer = 0x7000;
inline constexpr std::uint16_t kSpaceWaveform = 0x8000;

/// petmoco's drop and frame counters, 16 bits each, read-only, in the Ethernet debug space:
/// 0x4100 frames received, 0x4101 frames sent, 0x4100 + k the frames dropped for reason k
/// (docs/registers.md).
inline constexpr std::uint16_t kCounterBase = kSpaceEthDebug | 0x100;
inline constexpr int kNumCounters = 22;  ///< 0x4100 .. 0x4115

/// Broadcast read (Rev 7 hub): quadlet write {seq[15:0], board_mask[15:0]} to node 0x3F here.
inline constexpr std::uint16_t kBroadcastQueryAddress = 0x1800;
/// Broadcast read: hub data, block-read from the Ethernet-attached board.
inline constexpr std::uint16_t kHubDataAddress = 0x1000;

/// Other hardware versions the stock host accepts in discovery.
inline constexpr std::uint32_t kHardwareVersionDra1 = 0x64524131;  ///< "dRA1"
inline constexpr std::uint32_t kHardwareVersionBcfg = 0x42434647;  ///< "BCFG"
inline constexpr std::uint32_t kHardwareVersionTest = 0x54455354;  ///< "TEST"

/// IPADDR register value for an IPv4 address in host byte order: the first octet goes in [7:0]
/// (the stock host writes sin_addr.s_addr), so 169.254.0.100 is 0x6400FEA9.
constexpr std::uint32_t ipAddressRegisterValue(std::uint32_t ip) noexcept {
  return ((ip >> 24) & 0xFFu) | (((ip >> 16) & 0xFFu) << 8) | (((ip >> 8) & 0xFFu) << 16) |
         ((ip & 0xFFu) << 24);
}

}  // namespace petmoco::proto
