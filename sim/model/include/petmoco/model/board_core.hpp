// SPDX-License-Identifier: MIT
// Frame-level reference model of the board core (docs/board.md): network, 1394 requests, registers.
//
// The model sees one received frame at a time and answers it as `board_core` does: it decides
// (drop, reply or apply), counts, and returns the reply frame. It knows no cycles except the ones
// the caller gives it in CoreContext (docs/board.md section 8 says why that is exact).
//
// How the encoder bank is shared with the caller (the RTL-vs-model harness):
//  - `CoreContext::enc` points to the EncBank model in the state of the decision cycle (the bank
//    has taken the edge that took the frame's last byte). The model only READS it: quadlet and
//    block reads of channel registers use EncBank::readMux, the real-time block takes the six
//    fields of every channel from EncBank::channel(k) (the values of that cycle, which is what a
//    snapshot strobed in that cycle holds). `process` never steps or changes the bank.
//  - Channel-register writes of the frame (main space [15:12] = 0, [11:8] not decoded, channel
//    [7:4] = 1..8, offset [3:0] = 4 ENC_LOAD or 12 INDEX_STATUS: the only ones the bank acts on;
//    `addr` is the low byte, e.g. a write to 0x0124 gives 0x24) are returned, in request order, in
//    `CoreResult::enc_writes`. The caller applies them to its bank: one EncBank::step per write
//    with reg_wen = 1, reg_waddr = addr, reg_wdata = data (applyEncWrite does exactly that with
//    the given line levels: an extra edge, so RUN moves on by one per call), or, to stay in
//    lockstep with the RTL, set reg_wen/reg_waddr/reg_wdata on the bank step of the cycle in which
//    the RTL writes. With idle encoder lines the bank state after the writes does not depend on
//    that cycle (neither write touches RUN), so "apply them at the decision cycle" is exact.
//  - `CoreResult::rt_snapshot` says the frame was a real-time read: the RTL strobes the bank's
//    snap_i at the decision edge (only the bank's snapshot registers depend on it).
//  - Writes to the board registers (channel 0) are applied by `process` itself, in request order.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "petmoco/model/enc_bank.hpp"
#include "petmoco/model/interface_board.hpp"
#include "petmoco/model/prom_if.hpp"
#include "petmoco/proto/registers.hpp"

namespace petmoco::model {

/// Why a frame was dropped; the value is the index of its counter (0x4100 + value).
enum class Drop : int {
  kNone = 0,
  kMacError = 2,
  kShort,
  kLong,
  kNotOurMac,
  kEtherType,
  kArp,
  kIpHeader,
  kIpChecksum,
  kIpProtocol,
  kIcmp,
  kUdpHeader,
  kUdpChecksum,
  kUdpPort,
  kFwShort,
  kFwTcode,
  kFwLength,
  kFwDestBus,
  kFwNotOurNode,
  kFwBusGen,
  kFwTooLong
};
/// "kDropShort" style name ("kNone" for kNone, "?" for a value outside the enum).
const char* dropName(Drop d) noexcept;

// The counters are registers proto::kCounterBase + k, k < proto::kNumCounters.
inline constexpr int kCounterFramesReceived = 0;
inline constexpr int kCounterFramesSent = 1;
inline constexpr std::size_t kMaxFrameBytes = 1518;      ///< longer frames are kLong
inline constexpr std::size_t kMaxBlockReadBytes = 1440;  ///< longer BREADs are kFwTooLong
inline constexpr std::uint32_t kIpUnassigned = 0xFFFFFFFFu;
inline constexpr std::uint16_t kTimeoutReset = 0x1680;  ///< TIMEOUT reset value (30 ms)
inline constexpr std::uint8_t kPhyGapCountReset = 5;    ///< PHY register 1 at reset
inline constexpr std::size_t kRtBlockQuadlets = 60;     ///< the real-time block (8 channels)
/// The QLA build's real-time block: the Rev 7 block of 4 channels, then 4 INDEX_LATCH quadlets.
inline constexpr std::size_t kRtBlockQuadletsQla = 32;
inline constexpr int kHubEntryQuadlets = 29;  ///< Rev 7 hub entry: seq + 28 quadlets

/// What the harness knows about the cycle in which a frame is decided.
struct CoreContext {
  std::uint64_t decision_cycle = 0;  ///< docs/board.md section 8: the cycle after the last beat
  std::uint16_t rx_time = 0;         ///< cycles from the first to the last byte beat (saturated)
  /// The encoder bank model in the decision cycle's state; only read (see the file comment).
  /// nullptr: channel registers and the encoder fields of the real-time block read 0.
  EncBank* enc = nullptr;
  /// DIGIN value in the decision cycle (returned as given; model::diginOf gives the layout of
  /// each interface board from the lines and switches)
  std::uint32_t digin = 0;
  /// The PROM interface model in the decision cycle's state; only read (registers 8/9 and the PROM
  /// space 0x2000 show PromIf::peek). nullptr: they read 0.
  const PromIf* prom = nullptr;
  bool eth_init_ok = true;  ///< eth_init_ok_i (ETHRES [29])
  bool eth_link = true;     ///< eth_link_i (ETHRES [19])
};

/// One channel-register write for the encoder bank (reg_waddr_i, reg_wdata_i).
struct EncWrite {
  std::uint8_t addr = 0;  ///< [7:4] channel 1..15, [3:0] offset
  std::uint32_t data = 0;
};

/// One register-bus write for the PROM interface (prom_if's we_i, waddr_i, wdata_i): the command
/// register (main space, channel 0, offset 8) or the PROM space 0x2000 + k.
struct PromWrite {
  std::uint16_t addr = 0;
  std::uint32_t data = 0;
};

struct CoreResult {
  Drop drop = Drop::kNone;
  bool replied = false;
  /// The reply frame (destination MAC to the last byte; no FCS, not padded). Extra-data bytes 6-7
  /// (total time) are 0: the harness masks them (docs/board.md section 8).
  std::vector<std::uint8_t> reply;
  int reply_total_time_offset = -1;  ///< index of extra byte 6 in `reply`, or -1 (no extra data)
  bool applied = false;              ///< an accepted write frame (QWRITE/BWRITE): applied
  std::vector<EncWrite> enc_writes;  ///< channel-register writes, in request order
  /// PROM interface writes, in request order: the caller gives them to its PromIf, one edge each
  /// from the decision edge on (as the RTL's bus writes them, a few cycles apart; the interface's
  /// block buffer makes the outcome the same).
  std::vector<PromWrite> prom_writes;
  bool rt_snapshot = false;  ///< a real-time block read took a snapshot
};

/// One bank edge carrying a channel-register write, with the raw lines at the given levels.
void applyEncWrite(EncBank& bank, const EncWrite& w, std::uint32_t a = 0, std::uint32_t b = 0,
                   std::uint32_t index = 0);

/// The board core, frame by frame.
class BoardCore {
 public:
  /// State after a reset that ended at cycle 0, for the firmware built for `board`
  /// (docs/board_top.md, "Interface board": the 8-channel build "DQLA", or the QLA build "QLA1"
  /// with 4 channels, the Rev 7 QLA block and 5-quadlet real-time writes).
  /// @throws petmoco::ConfigError if board_id is outside 0..15.
  explicit BoardCore(int board_id, InterfaceBoard board = InterfaceBoard::kEightChannel);

  /// Every register and counter to its reset value. `cycle` plays the role of the decision cycle of
  /// a previous write and real-time read: the first real-time read at decision cycle d reports a
  /// timestamp of d - cycle - 1, and the watchdog has counted d - cycle cycles at d.
  void reset(std::uint64_t cycle);

  /// Takes one whole received frame (`mac_error` = tuser on its last byte) and decides it at
  /// `ctx.decision_cycle`. Calls must come in frame order with non-decreasing decision cycles.
  CoreResult process(const std::uint8_t* frame, std::size_t len, bool mac_error,
                     const CoreContext& ctx);

  /// What a bus read of `addr` (16 bits) returns in the state after the last processed frame, at
  /// cycle ctx.decision_cycle (watchdog bit), with ctx.enc and ctx.digin.
  std::uint32_t readRegister(std::uint16_t addr, const CoreContext& ctx) const;
  std::uint16_t counter(int k) const;              ///< 0x4100 + k (0 outside 0..21)
  std::uint32_t ipAddress() const { return ip_; }  ///< IPADDR (first octet in [7:0])
  /// STATUS [23] at `cycle` (with no write between the last frame and `cycle`).
  bool watchdogTimeout(std::uint64_t cycle) const;
  bool powerEnabled() const { return pwr_; }
  bool relayOn() const { return relay_; }
  std::uint8_t ampEnables(std::uint64_t cycle) const;  ///< [3:0], forced 0 while timed out
  std::uint16_t timeout() const { return timeout_; }
  int boardId() const { return board_id_; }
  InterfaceBoard interfaceBoard() const { return board_; }
  int numChannels() const { return num_enc_; }

 private:
  struct Rx;
  Drop receive(const Rx& rx, const CoreContext& ctx, CoreResult& res);
  Drop receiveArp(const Rx& rx, CoreResult& res);
  Drop receiveIpv4(const Rx& rx, const CoreContext& ctx, CoreResult& res);
  Drop receive1394(const Rx& rx, const std::uint8_t* payload, std::size_t payload_len,
                   const CoreContext& ctx, CoreResult& res);
  void countDrop(Drop d);
  void writeRegister(std::uint16_t addr, std::uint32_t data, std::uint64_t cycle, CoreResult& res);
  void writeStatus(std::uint32_t value, std::uint64_t cycle);
  void realTimeWrite(const std::uint8_t* data, std::size_t nbytes, bool broadcast,
                     std::uint64_t cycle);
  void refreshWatchdog(std::uint64_t cycle);
  std::uint32_t status(std::uint64_t cycle) const;
  std::uint32_t ethres(const CoreContext& ctx) const;
  std::uint8_t phyRegister(std::uint8_t reg) const;  ///< the PHY register file PHYDATA shows
  /// Takes the real-time sample at `cycle` (a real-time read or the broadcast query).
  void sample(std::uint64_t cycle, const CoreContext& ctx, CoreResult& res);
  std::uint32_t hubRead(std::uint16_t addr) const;  ///< the hub space 0x1000..0x1FFF
  std::uint8_t droppedMod256() const { return static_cast<std::uint8_t>(dropped_total_); }
  /// Wraps the 1394 reply `payload` (ending in its extra data) in the frame back to the sender.
  void finishReply(const Rx& rx, const std::uint8_t* payload, std::size_t size, CoreResult& res);

  int board_id_;
  InterfaceBoard board_;
  int num_enc_;  ///< model::numChannels(board_)
  std::array<std::uint8_t, 6> mac_;
  std::uint32_t ip_ = kIpUnassigned;
  std::uint32_t phyctrl_ = 0;
  std::uint8_t phy_addr_ = 1;  ///< PHY register of the last read request (PHYCTRL [12] = 0)
  std::uint8_t phy_reg1_ = kPhyGapCountReset;
  std::uint16_t timeout_ = kTimeoutReset;
  bool pwr_ = false;
  bool relay_ = false;
  std::uint8_t amp_ = 0;
  bool wdog_latched_ = false;     ///< STATUS [23] as of the last update
  std::uint64_t wdog_start_ = 0;  ///< r: the cycle the watchdog counter last restarted
  std::uint64_t rt_prev_ = 0;     ///< decision cycle of the previous real-time sample (or reset)
  std::array<std::uint32_t, kRtBlockQuadlets> sample_{};  ///< the latest real-time sample
  std::uint32_t hub_query_ = 0;  ///< the last broadcast query {seq, board mask}
  std::array<std::uint16_t, proto::kNumCounters> counters_{};
  std::uint64_t dropped_total_ = 0;  ///< every dropped frame (extra byte 3 = this mod 256)
  std::uint8_t eth_errors_ = 0;      ///< ETHRES [28:25] as bits [3:0]
  bool last_udp_ = false;            ///< ETHRES [20]
};

}  // namespace petmoco::model
