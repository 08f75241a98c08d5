// SPDX-License-Identifier: MIT
// Board core reference model: receive rules, ARP/ICMP, 1394 requests, registers and watchdog.
#include "petmoco/model/board_core.hpp"

#include <algorithm>
#include <string>

#include "petmoco/error.hpp"
#include "petmoco/proto/bytes.hpp"
#include "petmoco/proto/internet_checksum.hpp"
#include "petmoco/proto/packet.hpp"
#include "petmoco/proto/registers.hpp"
#include "petmoco/proto/rt_block.hpp"

namespace petmoco::model {
namespace {

using proto::loadBe16;
using proto::loadBe32;
using proto::onesComplementSum;
namespace board_reg = proto::board_reg;
namespace enc_reg = proto::enc_reg;

constexpr std::uint16_t kEtherArp = 0x0806;
constexpr std::uint16_t kEtherIpv4 = 0x0800;
constexpr std::size_t kEthHeader = 14;
constexpr std::size_t kIpHeader = 20;
constexpr std::size_t kUdpHeader = 8;
constexpr std::uint64_t kWdogMax = (1u << 24) - 1u;

int checkedBoardId(int id) {
  if (id < 0 || id > 15) {
    throw ConfigError("BoardCore: board id " + std::to_string(id) + " (the switch has 4 bits)");
  }
  return id;
}

void put16(std::vector<std::uint8_t>& v, std::uint16_t x) {
  v.push_back(static_cast<std::uint8_t>(x >> 8));
  v.push_back(static_cast<std::uint8_t>(x));
}
// IPADDR holds the first octet in [7:0]: its wire bytes are [7:0], [15:8], ...
void putIp(std::vector<std::uint8_t>& v, std::uint32_t ip) {
  for (int k = 0; k < 4; ++k) v.push_back(static_cast<std::uint8_t>(ip >> (8 * k)));
}
std::uint32_t loadIp(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

// The extra data of a reply: bus generation 0, the dropped-frame count mod 256 as the packet
// error count, the receive time; the total time is left to the test (0).
proto::ExtraData extraData(std::uint8_t flags, std::uint8_t dropped, std::uint16_t rx_time) {
  proto::ExtraData e;
  e.flags = flags;
  e.num_packet_error = dropped;
  e.receive_ticks = rx_time;
  return e;
}

bool isDropMacLength(Drop d) {
  return d == Drop::kMacError || d == Drop::kShort || d == Drop::kLong;
}
bool isDropIpv4(Drop d) {
  return d == Drop::kIpHeader || d == Drop::kIpChecksum || d == Drop::kIpProtocol;
}
bool isDropUdp(Drop d) {
  return d == Drop::kUdpHeader || d == Drop::kUdpChecksum || d == Drop::kUdpPort;
}

}  // namespace

const char* dropName(Drop d) noexcept {
  switch (d) {
    case Drop::kNone:
      return "kNone";
    case Drop::kMacError:
      return "kDropMacError";
    case Drop::kShort:
      return "kDropShort";
    case Drop::kLong:
      return "kDropLong";
    case Drop::kNotOurMac:
      return "kDropNotOurMac";
    case Drop::kEtherType:
      return "kDropEtherType";
    case Drop::kArp:
      return "kDropArp";
    case Drop::kIpHeader:
      return "kDropIpHeader";
    case Drop::kIpChecksum:
      return "kDropIpChecksum";
    case Drop::kIpProtocol:
      return "kDropIpProtocol";
    case Drop::kIcmp:
      return "kDropIcmp";
    case Drop::kUdpHeader:
      return "kDropUdpHeader";
    case Drop::kUdpChecksum:
      return "kDropUdpChecksum";
    case Drop::kUdpPort:
      return "kDropUdpPort";
    case Drop::kFwShort:
      return "kDropFwShort";
    case Drop::kFwTcode:
      return "kDropFwTcode";
    case Drop::kFwLength:
      return "kDropFwLength";
    case Drop::kFwDestBus:
      return "kDropFwDestBus";
    case Drop::kFwNotOurNode:
      return "kDropFwNotOurNode";
    case Drop::kFwBusGen:
      return "kDropFwBusGen";
    case Drop::kFwTooLong:
      return "kDropFwTooLong";
  }
  return "?";
}

void applyEncWrite(EncBank& bank, const EncWrite& w, std::uint32_t a, std::uint32_t b,
                   std::uint32_t index) {
  EncBankInputs in;
  in.a = a;
  in.b = b;
  in.index = index;
  in.reg_wen = true;
  in.reg_waddr = w.addr;
  in.reg_wdata = w.data;
  bank.step(in);
}

/// What the receive path keeps about the frame for the reply.
struct BoardCore::Rx {
  const std::uint8_t* f = nullptr;
  std::size_t len = 0;
  bool udp = false;  ///< the 1394 request came by UDP (else raw)
};

BoardCore::BoardCore(int board_id, InterfaceBoard board)
    : board_id_(checkedBoardId(board_id)),
      board_(board),
      num_enc_(model::numChannels(board)),
      mac_(proto::boardMac(board_id)) {
  reset(0);
}

void BoardCore::reset(std::uint64_t cycle) {
  ip_ = kIpUnassigned;
  phyctrl_ = 0;
  phy_addr_ = 1;
  phy_reg1_ = kPhyGapCountReset;
  timeout_ = kTimeoutReset;
  pwr_ = relay_ = false;
  amp_ = 0;
  wdog_latched_ = false;
  wdog_start_ = cycle;
  rt_prev_ = cycle;
  sample_.fill(0);
  hub_query_ = 0;
  counters_.fill(0);
  dropped_total_ = 0;
  eth_errors_ = 0;
  last_udp_ = false;
}

std::uint16_t BoardCore::counter(int k) const {
  return (k >= 0 && k < proto::kNumCounters) ? counters_[static_cast<std::size_t>(k)]
                                             : std::uint16_t{0};
}

bool BoardCore::watchdogTimeout(std::uint64_t cycle) const {
  if (wdog_latched_) return true;
  if (timeout_ == 0) return false;
  const std::uint64_t count = cycle > wdog_start_ ? std::min(cycle - wdog_start_, kWdogMax) : 0;
  return (count >> 8) >= timeout_;
}

std::uint8_t BoardCore::ampEnables(std::uint64_t cycle) const {
  return watchdogTimeout(cycle) ? std::uint8_t{0} : amp_;
}

std::uint32_t BoardCore::status(std::uint64_t cycle) const {
  const std::uint32_t amp = ampEnables(cycle);
  const std::uint32_t pwr = pwr_ ? 1u : 0u;
  const std::uint32_t relay = relay_ ? 1u : 0u;
  return (static_cast<std::uint32_t>(num_enc_) << 28) |
         (static_cast<std::uint32_t>(board_id_) << 24) |
         (static_cast<std::uint32_t>(watchdogTimeout(cycle)) << 23) | (pwr << 19) | (pwr << 18) |
         (relay << 17) | (relay << 16) | (amp << 8) | amp;
}

std::uint8_t BoardCore::phyRegister(std::uint8_t reg) const {
  if (reg == 0) return static_cast<std::uint8_t>(board_id_ << 2);  // node = board id, R = CPS = 0
  if (reg == 1) return phy_reg1_;                                  // RHB, IBR, gap count
  return 0;
}

std::uint32_t BoardCore::ethres(const CoreContext& ctx) const {
  std::uint32_t sum = 0;
  for (int k = 2; k < proto::kNumCounters; ++k) sum += counters_[static_cast<std::size_t>(k)];
  sum = std::min<std::uint32_t>(sum, 0xFFFFu);
  return (1u << 31) | (static_cast<std::uint32_t>(ctx.eth_init_ok) << 29) |
         (static_cast<std::uint32_t>(eth_errors_ & 0xFu) << 25) |
         (static_cast<std::uint32_t>(last_udp_) << 20) |
         (static_cast<std::uint32_t>(ctx.eth_link) << 19) | sum;
}

std::uint32_t BoardCore::readRegister(std::uint16_t addr, const CoreContext& ctx) const {
  if (PromIf::hit(addr)) return ctx.prom != nullptr ? ctx.prom->peek(addr) : 0u;
  if ((addr & proto::kSpaceMask) == proto::kSpaceHub) return hubRead(addr);
  if ((addr & proto::kSpaceMask) == proto::kSpaceMain) {  // [11:8] not decoded (as Rev 7)
    const auto low = static_cast<std::uint8_t>(addr);
    if ((low >> 4) != 0) return ctx.enc != nullptr ? ctx.enc->readMux(low) : 0u;
    switch (addr & 0xF) {
      case board_reg::kStatus:
        return status(ctx.decision_cycle);
      case board_reg::kPhyCtrl:
        return phyctrl_;
      case board_reg::kPhyData:
        return (static_cast<std::uint32_t>(phy_addr_) << 8) | phyRegister(phy_addr_);
      case board_reg::kTimeout:
        return timeout_;
      case board_reg::kVersion:
        return hardwareVersion(board_);
      case board_reg::kFVersion:
        return proto::kFirmwareVersion;
      case board_reg::kDigIn:
        return ctx.digin;
      case board_reg::kIpAddr:
        return ip_;
      case board_reg::kEthRes:
        return ethres(ctx);
      default:
        return 0u;  // 5 TEMPSNS, 6, 13, 14, 15 DEBUG (8, 9: the PROM interface)
    }
  }
  if (addr >= proto::kCounterBase && addr < proto::kCounterBase + proto::kNumCounters) {
    return counters_[static_cast<std::size_t>(addr - proto::kCounterBase)];
  }
  return 0u;
}

void BoardCore::sample(std::uint64_t cycle, const CoreContext& ctx, CoreResult& res) {
  proto::FeedbackRaw block;
  const std::uint64_t dt = cycle > rt_prev_ ? cycle - rt_prev_ - 1 : 0;
  block.timestamp = static_cast<std::uint32_t>(std::min<std::uint64_t>(dt, 0xFFFFFFFFu));
  rt_prev_ = cycle;
  res.rt_snapshot = true;
  block.status = status(cycle);
  block.digital_in = ctx.digin;
  if (ctx.enc != nullptr) {
    const int ne = std::min(ctx.enc->numEnc(), num_enc_);
    for (int k = 0; k < ne; ++k) {
      const EncChannel& c = ctx.enc->channel(k + 1);
      proto::ChannelRaw& raw = block.channel[static_cast<std::size_t>(k)];
      raw.position = c.encData();
      raw.period = c.period();
      raw.qtr1 = c.qtr1();
      raw.qtr5 = c.qtr5();
      raw.run = c.run();
      raw.index_latch = c.indexLatch();
    }
  }
  std::array<std::uint8_t, 4 * kRtBlockQuadlets> data{};
  if (num_enc_ == proto::kNumEncoders) {
    proto::encodePetmocoBlock(data.data(), data.size(), block);
  } else {
    // The Rev 7 block of num_enc_ channels, then their INDEX_LATCH quadlets; 0 after them.
    proto::encodeRev7Block(data.data(), data.size(), block, num_enc_);
    const std::size_t latch0 = proto::rev7BlockQuadlets(num_enc_);
    for (int k = 0; k < num_enc_; ++k) {
      proto::storeBe32(data.data() + 4 * (latch0 + static_cast<std::size_t>(k)),
                       block.channel[static_cast<std::size_t>(k)].index_latch);
    }
  }
  for (std::size_t k = 0; k < sample_.size(); ++k) sample_[k] = loadBe32(data.data() + 4 * k);
}

std::uint32_t BoardCore::hubRead(std::uint16_t addr) const {
  if (addr == proto::kBroadcastQueryAddress) return hub_query_;
  if ((addr & 0xF800u) != proto::kHubDataAddress) return 0u;  // 0x1801..0x1FFF read 0
  // With only this board on the hub: our entry is at 29 x (boards in the mask below us).
  const std::uint32_t mask = hub_query_ & 0xFFFFu;
  if (((mask >> board_id_) & 1u) == 0) return 0u;
  int below = 0;
  for (int b = 0; b < board_id_; ++b) below += static_cast<int>((mask >> b) & 1u);
  const int k = addr & 0x7FF;
  const int j = k - kHubEntryQuadlets * below;
  if (j < 0 || j >= kHubEntryQuadlets) return 0u;
  if (j == 0) return hub_query_ & 0xFFFF0000u;  // {seq, 2'b00, update time 0}
  return sample_[static_cast<std::size_t>(j - 1)];
}

void BoardCore::refreshWatchdog(std::uint64_t cycle) {
  if (watchdogTimeout(cycle)) {
    wdog_latched_ = true;
    amp_ = 0;  // forced off while latched; a power-up command has to enable them again
  }
  wdog_start_ = cycle;
}

void BoardCore::writeStatus(std::uint32_t v, std::uint64_t cycle) {
  const bool powerup = ((v >> 18) & 3u) == 3u || (v & 0xF00u) != 0;
  if (powerup) {
    wdog_latched_ = false;
    wdog_start_ = cycle;
  }
  const bool pwr_before = pwr_;
  if (v & (1u << 19)) pwr_ = (v >> 18) & 1u;
  if (v & (1u << 17)) relay_ = (v >> 16) & 1u;
  for (unsigned k = 0; k < 4; ++k) {
    if ((v >> (8 + k)) & 1u) {
      const bool on = ((v >> k) & 1u) && pwr_before;
      amp_ = static_cast<std::uint8_t>(on ? (amp_ | (1u << k)) : (amp_ & ~(1u << k)));
    }
  }
  // [21:20] = 11 (reboot) is ignored.
}

void BoardCore::writeRegister(std::uint16_t addr, std::uint32_t data, std::uint64_t cycle,
                              CoreResult& res) {
  // The PROM interface takes its command register and its space (prom_if decodes them itself).
  const bool prom_cmd =
      (addr & proto::kSpaceMask) == proto::kSpaceMain && (addr & 0xF0u) == 0 && (addr & 0xFu) == 8;
  if (prom_cmd || (addr & proto::kSpaceMask) == proto::kSpacePromM25P16) {
    res.prom_writes.push_back(PromWrite{addr, data});
    return;
  }
  // Other writes go only to the main space; [11:8] not decoded.
  if ((addr & proto::kSpaceMask) != proto::kSpaceMain) return;
  const auto low = static_cast<std::uint8_t>(addr);
  const int ch = low >> 4;
  if (ch != 0) {
    const int off = low & 0xF;
    if (ch <= proto::kNumEncoders && (off == enc_reg::kLoad || off == enc_reg::kIndexStatus)) {
      res.enc_writes.push_back(EncWrite{low, data});
    }
    return;
  }
  switch (addr & 0xF) {
    case board_reg::kStatus:
      writeStatus(data, cycle);
      break;
    case board_reg::kPhyCtrl:
      phyctrl_ = data;
      // The PHY request: [12] = 0 reads register [3:0], [12] = 1 writes [7:0] to register [11:8].
      if ((data & 0x1000u) == 0) {
        phy_addr_ = static_cast<std::uint8_t>(data & 0xFu);
      } else if (((data >> 8) & 0xFu) == 1) {
        phy_reg1_ = static_cast<std::uint8_t>(data);
      }
      break;
    case board_reg::kTimeout:
      timeout_ = static_cast<std::uint16_t>(data);
      break;
    case board_reg::kIpAddr:
      ip_ = data;
      break;
    case board_reg::kEthRes:
      eth_errors_ = 0;
      break;
    default:
      break;
  }
}

void BoardCore::realTimeWrite(const std::uint8_t* data, std::size_t nbytes, bool broadcast,
                              std::uint64_t cycle) {
  // One Rev 7 write block (a DAC quadlet per channel, 8 or 4, and the control quadlet) per board;
  // a broadcast carries one per board, each found by the board id in its first DAC quadlet.
  const std::size_t group_bytes = 4 * proto::rev7WriteBlockQuadlets(num_enc_);
  proto::WriteBlockRaw group;
  bool found = false;
  for (std::size_t off = 0; off + group_bytes <= nbytes && !found; off += group_bytes) {
    if (proto::decodeRev7WriteBlock(data + off, group_bytes, num_enc_, group) !=
        proto::CodecError::kOk) {
      break;
    }
    found = !broadcast || ((group.dac[0] >> 24) & 0xFu) == static_cast<std::uint32_t>(board_id_);
  }
  if (!found) return;
  bool any_valid = false;
  for (int k = 0; k < num_enc_; ++k) {
    any_valid = any_valid || (group.dac[static_cast<std::size_t>(k)] >> 31) != 0;
  }
  const std::uint32_t ctrl = group.control & 0xFFFFFu;
  if (ctrl != 0 || !any_valid) writeStatus(ctrl, cycle);
}

void BoardCore::countDrop(Drop d) {
  std::uint16_t& c = counters_[static_cast<std::size_t>(d)];
  if (c != 0xFFFFu) ++c;
  ++dropped_total_;
  if (isDropMacLength(d)) eth_errors_ |= 0x8u;     // [28]
  if (isDropIpv4(d)) eth_errors_ |= 0x4u;          // [27]
  if (isDropUdp(d)) eth_errors_ |= 0x2u;           // [26]
  if (d == Drop::kFwDestBus) eth_errors_ |= 0x1u;  // [25]
}

CoreResult BoardCore::process(const std::uint8_t* frame, std::size_t len, bool mac_error,
                              const CoreContext& ctx) {
  CoreResult res;
  if (counters_[kCounterFramesReceived] != 0xFFFFu) ++counters_[kCounterFramesReceived];
  Drop d;
  if (mac_error) {
    d = Drop::kMacError;
  } else if (len < kEthHeader) {
    d = Drop::kShort;
  } else if (len > kMaxFrameBytes) {
    d = Drop::kLong;
  } else {
    Rx rx;
    rx.f = frame;
    rx.len = len;
    d = receive(rx, ctx, res);
  }
  res.drop = d;
  // receive() counts its own drops before it builds an extra-only reply; count the rest here.
  if (d == Drop::kMacError || d == Drop::kShort || d == Drop::kLong) countDrop(d);
  if (res.replied && counters_[kCounterFramesSent] != 0xFFFFu) ++counters_[kCounterFramesSent];
  return res;
}

Drop BoardCore::receive(const Rx& rx, const CoreContext& ctx, CoreResult& res) {
  Drop d;
  const std::uint8_t* f = rx.f;
  const bool ours = std::equal(mac_.begin(), mac_.end(), f);
  const bool bcast = std::all_of(f, f + 6, [](std::uint8_t b) { return b == 0xFF; });
  const std::uint16_t type = loadBe16(f + 12);
  if (!ours && !bcast) {
    d = Drop::kNotOurMac;
  } else if (type < 1024) {
    Rx raw = rx;
    raw.udp = false;
    return receive1394(raw, f + kEthHeader, rx.len - kEthHeader, ctx, res);
  } else if (type == kEtherArp) {
    d = receiveArp(rx, res);
  } else if (type == kEtherIpv4) {
    return receiveIpv4(rx, ctx, res);
  } else {
    d = Drop::kEtherType;
  }
  if (d != Drop::kNone) countDrop(d);
  return d;
}

Drop BoardCore::receiveArp(const Rx& rx, CoreResult& res) {
  const std::uint8_t* f = rx.f;
  if (rx.len < 42 || loadBe16(f + 14) != 1 || loadBe16(f + 16) != kEtherIpv4 || f[18] != 6 ||
      f[19] != 4 || loadBe16(f + 20) != 1) {
    return Drop::kArp;
  }
  const std::uint32_t target = loadIp(f + 38);
  if (ip_ == kIpUnassigned) ip_ = target;  // Rev 7: "will be removed"
  if (target != ip_) return Drop::kArp;
  std::vector<std::uint8_t>& r = res.reply;
  r.reserve(42);
  r.insert(r.end(), f + 6, f + 12);  // to the sender's (Ethernet source) MAC
  r.insert(r.end(), mac_.begin(), mac_.end());
  put16(r, kEtherArp);
  put16(r, 1);
  put16(r, kEtherIpv4);
  r.push_back(6);
  r.push_back(4);
  put16(r, 2);
  r.insert(r.end(), mac_.begin(), mac_.end());
  putIp(r, ip_);
  r.insert(r.end(), f + 22, f + 28);  // requester MAC (ARP sender hardware address)
  r.insert(r.end(), f + 28, f + 32);  // requester IP (ARP sender protocol address)
  res.replied = true;
  return Drop::kNone;
}

namespace {

// The IPv4 header of a reply (docs/board.md section 5), checksum computed.
void putIpHeader(std::vector<std::uint8_t>& r, std::size_t total_len, std::uint8_t protocol,
                 std::uint32_t src_ip, const std::uint8_t* dst_ip_wire) {
  const std::size_t start = r.size();
  r.push_back(0x45);
  r.push_back(0x00);
  put16(r, static_cast<std::uint16_t>(total_len));
  put16(r, 0);       // identification
  put16(r, 0x4000);  // DF
  r.push_back(64);   // TTL
  r.push_back(protocol);
  put16(r, 0);  // checksum, below
  putIp(r, src_ip);
  r.insert(r.end(), dst_ip_wire, dst_ip_wire + 4);
  const std::uint16_t ck = proto::internetChecksum(r.data() + start, kIpHeader);
  r[start + 10] = static_cast<std::uint8_t>(ck >> 8);
  r[start + 11] = static_cast<std::uint8_t>(ck);
}

}  // namespace

Drop BoardCore::receiveIpv4(const Rx& rx, const CoreContext& ctx, CoreResult& res) {
  const std::uint8_t* f = rx.f;
  const std::size_t ip_avail = rx.len - kEthHeader;
  Drop d = Drop::kNone;
  std::size_t total = 0;
  if (rx.len < kEthHeader + kIpHeader || (f[14] >> 4) != 4 || (f[14] & 0xF) != 5) {
    d = Drop::kIpHeader;
  } else {
    total = loadBe16(f + 16);
    const std::uint16_t frag = loadBe16(f + 20);
    if (total < kIpHeader || total > ip_avail || (frag & 0x2000u) != 0 || (frag & 0x1FFFu) != 0) {
      d = Drop::kIpHeader;
    } else if (onesComplementSum(f + 14, kIpHeader) != 0xFFFFu) {
      d = Drop::kIpChecksum;
    }
  }
  if (d != Drop::kNone) {
    countDrop(d);
    return d;
  }
  if (ip_ == kIpUnassigned && f[33] != 255) ip_ = loadIp(f + 30);
  const std::uint8_t protocol = f[23];
  const std::uint8_t* l4 = f + kEthHeader + kIpHeader;
  const std::size_t l4_len = total - kIpHeader;
  if (protocol == 1) {
    if (l4_len < 8 || onesComplementSum(l4, l4_len) != 0xFFFFu || l4[0] != 8 || l4[1] != 0) {
      countDrop(Drop::kIcmp);
      return Drop::kIcmp;
    }
    std::vector<std::uint8_t>& r = res.reply;
    r.reserve(kEthHeader + total);
    r.insert(r.end(), f + 6, f + 12);
    r.insert(r.end(), mac_.begin(), mac_.end());
    put16(r, kEtherIpv4);
    putIpHeader(r, total, 1, ip_, f + 26);
    r.insert(r.end(), l4, l4 + l4_len);
    std::uint8_t* icmp = r.data() + kEthHeader + kIpHeader;
    icmp[0] = 0;  // echo reply
    // RFC 1624 eqn. 3: HC' = ~(~HC + ~m + m'), m = 0x0800 (type 8 code 0), m' = 0x0000.
    const std::uint32_t hc = loadBe16(icmp + 2);
    std::uint32_t sum = (~hc & 0xFFFFu) + (~0x0800u & 0xFFFFu) + 0x0000u;
    while (sum >> 16) sum = (sum & 0xFFFFu) + (sum >> 16);
    const auto hc2 = static_cast<std::uint16_t>(~sum);
    icmp[2] = static_cast<std::uint8_t>(hc2 >> 8);
    icmp[3] = static_cast<std::uint8_t>(hc2);
    res.replied = true;
    return Drop::kNone;
  }
  if (protocol == 17) {
    if (l4_len < kUdpHeader || loadBe16(l4 + 4) != l4_len) {
      d = Drop::kUdpHeader;
    } else if (loadBe16(l4 + 6) != 0) {
      // Pseudo-header: source IP, destination IP, 0, 17, UDP length.
      const std::uint32_t pseudo = proto::udpPseudoHeaderSum(f + 26, l4_len);
      if (onesComplementSum(l4, l4_len, pseudo) != 0xFFFFu) d = Drop::kUdpChecksum;
    }
    if (d == Drop::kNone && loadBe16(l4 + 2) != proto::kUdpPort) d = Drop::kUdpPort;
    if (d != Drop::kNone) {
      countDrop(d);
      return d;
    }
    Rx udp = rx;
    udp.udp = true;
    return receive1394(udp, l4 + kUdpHeader, l4_len - kUdpHeader, ctx, res);
  }
  countDrop(Drop::kIpProtocol);
  return Drop::kIpProtocol;
}

Drop BoardCore::receive1394(const Rx& rx, const std::uint8_t* payload, std::size_t payload_len,
                            const CoreContext& ctx, CoreResult& res) {
  last_udp_ = rx.udp;
  const std::uint64_t cycle = ctx.decision_cycle;
  // The fields of FwCtrl and q0..q3 come from proto; what the board makes of them is decided here.
  proto::RequestFields q;
  const bool whole_header = proto::readRequestFields(payload, payload_len, q);
  const std::size_t pkt_len = payload_len >= 2 ? payload_len - 2 : 0;
  const std::uint8_t* p = payload + 2;
  const unsigned tcode = q.tcode;
  const std::size_t n = q.length();
  Drop d = Drop::kNone;
  if (!whole_header) {
    d = Drop::kFwShort;
  } else if (tcode != 0 && tcode != 1 && tcode != 4 && tcode != 5) {
    d = Drop::kFwTcode;
  } else if ((tcode == 0 && pkt_len < 20) || (tcode == 5 && pkt_len < 20) ||
             (tcode == 1 && pkt_len < 20 + n) ||
             ((tcode == 1 || tcode == 5) && (n == 0 || (n % 4) != 0))) {
    d = Drop::kFwLength;
  }
  const bool broadcast = q.node == proto::kBroadcastNode;
  const bool read = tcode == 4 || tcode == 5;
  bool extra_only = false;
  if (d == Drop::kNone) {
    if (q.dest_bus != proto::kLocalBus) {
      d = Drop::kFwDestBus;
    } else if (q.node != static_cast<std::uint32_t>(board_id_) && !broadcast) {
      d = Drop::kFwNotOurNode;
    } else if (q.bus_generation != 0 && !broadcast) {
      d = Drop::kFwBusGen;
      extra_only = read;
    } else if (tcode == 5 && n > kMaxBlockReadBytes) {
      d = Drop::kFwTooLong;
      extra_only = true;
    }
  }
  std::array<std::uint8_t, proto::kMaxDatagramSize> reply{};
  if (d != Drop::kNone) {
    countDrop(d);
    if (extra_only) {
      const proto::EncodeResult r = proto::encodeExtraOnlyResponse(
          reply.data(), reply.size(),
          extraData(proto::kExtraPacketDropped, droppedMod256(), ctx.rx_time));
      finishReply(rx, reply.data(), r.size, res);
    }
    return d;
  }

  const auto addr = static_cast<std::uint16_t>(q.address);
  if (!read) {
    res.applied = true;
    refreshWatchdog(cycle);
    if (tcode == 0) {
      if (addr == proto::kBroadcastQueryAddress) {
        // The broadcast query samples the block in the decision cycle (as a real-time read).
        hub_query_ = q.q3;
        sample(cycle, ctx, res);
      }
      writeRegister(addr, q.q3, cycle, res);
    } else if (addr == 0) {
      realTimeWrite(p + 20, n, broadcast, cycle);
    } else {
      for (std::size_t k = 0; k < n / 4; ++k) {
        writeRegister(static_cast<std::uint16_t>(addr + k), loadBe32(p + 20 + 4 * k), cycle, res);
      }
    }
    return Drop::kNone;
  }

  // Reply: the 1394 header from the request (CRCs 0, as Rev 7), data, extra data.
  proto::ReplyHeader h;
  h.dest_id = q.source_id;
  h.tl = q.tl;
  h.source_node = static_cast<std::uint8_t>(board_id_);
  h.source_bus = proto::kLocalBus;
  const proto::ExtraData extra = extraData(0, droppedMod256(), ctx.rx_time);
  proto::EncodeResult r;
  if (tcode == 4) {
    r = proto::encodeQuadResponse(reply.data(), reply.size(), h, readRegister(addr, ctx), extra,
                                  proto::CrcFill::kZero);
  } else if (addr == 0) {
    // The real-time block, snapshot of this cycle; a shorter read gets its first n bytes, a
    // longer one zeros after it.
    sample(cycle, ctx, res);
    std::array<std::uint8_t, kMaxBlockReadBytes> data{};
    for (std::size_t k = 0; k < sample_.size(); ++k)
      proto::storeBe32(data.data() + 4 * k, sample_[k]);
    r = proto::encodeBlockResponse(reply.data(), reply.size(), h, data.data(), n, extra,
                                   proto::CrcFill::kZero);
  } else {
    std::array<std::uint32_t, kMaxBlockReadBytes / 4> quadlets{};
    for (std::size_t k = 0; k < n / 4; ++k) {
      quadlets[k] = readRegister(static_cast<std::uint16_t>(addr + k), ctx);
    }
    r = proto::encodeBlockResponseQuadlets(reply.data(), reply.size(), h, quadlets.data(), n / 4,
                                           extra, proto::CrcFill::kZero);
  }
  finishReply(rx, reply.data(), r.size, res);
  return Drop::kNone;
}

void BoardCore::finishReply(const Rx& rx, const std::uint8_t* payload, std::size_t size,
                            CoreResult& res) {
  const std::uint8_t* f = rx.f;
  std::vector<std::uint8_t>& r = res.reply;
  r.clear();
  r.reserve(kEthHeader + kIpHeader + kUdpHeader + size);
  r.insert(r.end(), f + 6, f + 12);
  r.insert(r.end(), mac_.begin(), mac_.end());
  if (rx.udp) {
    put16(r, kEtherIpv4);
    const std::size_t udp_len = kUdpHeader + size;
    putIpHeader(r, kIpHeader + udp_len, 17, ip_, f + 26);
    put16(r, proto::kUdpPort);
    r.push_back(f[34]);  // the request's source port
    r.push_back(f[35]);
    put16(r, static_cast<std::uint16_t>(udp_len));
    put16(r, 0);
  } else {
    put16(r, static_cast<std::uint16_t>(size));
  }
  // Every reply ends with the 8 bytes of extra data; bytes 6-7 of them are the total time.
  res.reply_total_time_offset = static_cast<int>(r.size() + size) - 2;
  r.insert(r.end(), payload, payload + size);
  res.replied = true;
}

}  // namespace petmoco::model
