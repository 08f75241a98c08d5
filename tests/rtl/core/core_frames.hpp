// SPDX-License-Identifier: MIT
// Request frames for the board-core tests: 1394 requests (built with the proto codec) carried by
// UDP or raw Ethernet, and the helpers that say which reply bytes hold free-running registers.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "petmoco/proto/packet.hpp"
#include "petmoco/simnet/eth_frame.hpp"

namespace petmoco::test {

inline const simnet::Mac kHostMac{0x02, 0x00, 0x00, 0x00, 0x00, 0x01};
inline constexpr simnet::Ip4 kHostIp = simnet::ip4(169, 254, 0, 1);
inline constexpr simnet::Ip4 kBoardIp = simnet::ip4(169, 254, 0, 100);

struct Fw {
  std::uint8_t node = 0;
  std::uint8_t tl = 0;
  std::uint8_t gen = 0;
  std::uint8_t flags = proto::kFwCtrlNoForward;
};

inline proto::RequestHeader header(const Fw& fw, std::uint16_t addr) {
  proto::RequestHeader h;
  h.fw_flags = fw.flags;
  h.bus_generation = fw.gen;
  h.node = fw.node;
  h.tl = fw.tl;
  h.address = addr;
  return h;
}

inline std::vector<std::uint8_t> bytesOf(const std::uint8_t* p, std::size_t n) {
  return {p, p + n};
}

inline std::vector<std::uint8_t> quadReadReq(const Fw& fw, std::uint16_t addr) {
  std::uint8_t buf[64];
  auto r = proto::encodeQuadRead(buf, sizeof buf, header(fw, addr));
  return bytesOf(buf, r.size);
}
inline std::vector<std::uint8_t> quadWriteReq(const Fw& fw, std::uint16_t addr, std::uint32_t v) {
  std::uint8_t buf[64];
  auto r = proto::encodeQuadWrite(buf, sizeof buf, header(fw, addr), v);
  return bytesOf(buf, r.size);
}
inline std::vector<std::uint8_t> blockReadReq(const Fw& fw, std::uint16_t addr,
                                              std::size_t nbytes) {
  std::uint8_t buf[64];
  auto r = proto::encodeBlockRead(buf, sizeof buf, header(fw, addr), nbytes);
  return bytesOf(buf, r.size);
}
inline std::vector<std::uint8_t> blockWriteReq(const Fw& fw, std::uint16_t addr,
                                               const std::vector<std::uint32_t>& q) {
  std::vector<std::uint8_t> buf(64 + 4 * q.size());
  auto r =
      proto::encodeBlockWriteQuadlets(buf.data(), buf.size(), header(fw, addr), q.data(), q.size());
  buf.resize(r.size);
  return buf;
}

/// A 1394 request datagram carried by UDP to the board.
inline std::vector<std::uint8_t> viaUdp(int board_id, const std::vector<std::uint8_t>& req,
                                        std::uint16_t sport = 40000, std::uint16_t dport = 1394) {
  return simnet::padded(
      simnet::udpFrame(simnet::boardMac(board_id), kHostMac, kHostIp, kBoardIp, sport, dport, req));
}

/// The same carried by raw Ethernet (EtherType = payload length).
inline std::vector<std::uint8_t> viaRaw(int board_id, const std::vector<std::uint8_t>& req) {
  auto f = simnet::ethHeader(simnet::boardMac(board_id), kHostMac,
                             static_cast<std::uint16_t>(req.size()));
  f.insert(f.end(), req.begin(), req.end());
  return simnet::padded(f);
}

/// True for the registers that change by themselves every cycle (RUN of a channel).
inline bool freeRunning(std::uint16_t addr) {
  return (addr & 0xF000) == 0 && ((addr >> 4) & 0xF) >= 1 && ((addr >> 4) & 0xF) <= 8 &&
         (addr & 0xF) == 10;
}

/// One random frame to board `board_id`: a valid request of some kind, often mutated (bit flips,
/// truncation, junk tails, wrong length fields and tcodes, huge lengths, junk, a bad FCS in `bad`).
/// Writes stay away from TIMEOUT (3).
/// With `since_freeze` false, the requests leave out the registers whose behaviour changed on
/// purpose after the frozen copy of the core was taken (tests/rtl/frozen): PHYDATA (2, the PHY
/// register echo), the PROM registers (8, 9), the broadcast query and hub space (0x1800, 0x1000)
/// and the PROM space (0x2000).
/// Mutated bytes may still reach them by chance; the frozen comparison's fixed seed does not.
inline std::vector<std::uint8_t> fuzzFrame(std::mt19937_64& rng, int board_id, Fw fw, bool& bad,
                                           bool since_freeze = true) {
  auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<unsigned>(n)); };
  fw.tl = static_cast<std::uint8_t>(pick(64));
  if (pick(8) == 0) fw.node = static_cast<std::uint8_t>(pick(64));
  if (pick(16) == 0) fw.gen = static_cast<std::uint8_t>(pick(256));
  // Writes stay away from TIMEOUT (3): the watchdog is off for the fuzz (see below).
  static constexpr std::uint16_t kAddrs[] = {0,    1,    2,    4,      7,      10,     11,
                                             12,   15,   0x14, 0x15,   0x16,   0x1C,   0x24,
                                             0x4C, 0x8C, 0x8A, 0x4100, 0x4105, 0x1800, 0x2000};
  // Registers whose behaviour changed on purpose after the freeze (see above).
  auto changed_since_freeze = [](std::uint16_t a) { return a == 2 || a == 0x1800 || a == 0x2000; };
  std::uint16_t addr = kAddrs[pick(sizeof kAddrs / sizeof kAddrs[0])];
  while (!since_freeze && changed_since_freeze(addr))
    addr = kAddrs[pick(sizeof kAddrs / sizeof kAddrs[0])];
  std::vector<std::uint8_t> req;
  switch (pick(6)) {
    case 0:
      req = quadReadReq(fw, addr);
      break;
    case 1:
      req = quadWriteReq(fw, addr == 3 ? 4 : addr, static_cast<std::uint32_t>(rng()));
      break;
    case 2: {
      std::uint16_t from = pick(2) ? 0 : addr;
      // From below register 10, a block would cover PHYDATA and the PROM registers 8/9.
      if (!since_freeze && from > 0 && from < 10) from = 10;
      req = blockReadReq(fw, from, 4 * static_cast<std::size_t>(1 + pick(80)));
    } break;
    case 3: {
      std::vector<std::uint32_t> q(static_cast<std::size_t>(1 + pick(20)));
      for (auto& v : q) v = static_cast<std::uint32_t>(rng());
      req = blockWriteReq(fw, pick(2) ? 0 : static_cast<std::uint16_t>(0x14 + 16 * pick(8)), q);
      break;
    }
    case 4: {
      std::vector<std::uint8_t> data(static_cast<std::size_t>(pick(64)));
      for (auto& v : data) v = static_cast<std::uint8_t>(rng());
      return simnet::padded(simnet::pingFrame(simnet::boardMac(fw.node & 0xF), kHostMac, kHostIp,
                                              kBoardIp, static_cast<std::uint16_t>(rng()), 1,
                                              data));
    }
    default:
      req = quadReadReq(fw, addr);
      break;
  }
  std::vector<std::uint8_t> f =
      pick(4) == 0 ? viaRaw(board_id, req) : viaUdp(board_id, req, 40000, pick(16) ? 1394 : 1395);
  // Mutations: bit flips, truncation, junk tails, wrong length fields, wrong tcodes, huge lengths.
  switch (pick(10)) {
    case 0:
      break;  // valid
    case 1:
      for (int k = 1 + pick(4); k > 0; --k)
        f[static_cast<std::size_t>(pick(static_cast<int>(f.size())))] ^=
            static_cast<std::uint8_t>(1 << pick(8));
      break;
    case 2:
      f.resize(static_cast<std::size_t>(pick(static_cast<int>(f.size()) + 1)));
      break;
    case 3:
      for (int k = pick(40); k > 0; --k) f.push_back(static_cast<std::uint8_t>(rng()));
      break;
    case 4:  // wrong IPv4 or UDP length field (checksums left as they were)
      if (f.size() > 40)
        f[static_cast<std::size_t>(pick(2) ? 17 : 39)] ^= static_cast<std::uint8_t>(1 + pick(255));
      break;
    case 5:  // wrong tcode in the 1394 header (UDP: byte 47, raw: 19)
      if (f.size() > 47) f[f[12] == 0x08 ? 47 : 19] = static_cast<std::uint8_t>(pick(16) << 4);
      break;
    case 6:  // a huge block length
      if (f.size() > 57) {
        f[f[12] == 0x08 ? 56 : 28] = static_cast<std::uint8_t>(rng());
        f[f[12] == 0x08 ? 57 : 29] = static_cast<std::uint8_t>(rng() & 0xFC);
      }
      break;
    case 7: {  // pure junk of any length up to 1600
      f.resize(static_cast<std::size_t>(pick(1600)));
      for (auto& v : f) v = static_cast<std::uint8_t>(rng());
      if (f.size() >= 6 && pick(2)) {
        const auto mac = simnet::boardMac(board_id);
        for (int i = 0; i < 6; ++i)
          f[static_cast<std::size_t>(i)] = mac[static_cast<std::size_t>(i)];
      }
      break;
    }
    case 8:
      bad = true;
      break;  // the MAC saw a bad FCS
    default:  // destination bus
      if (f.size() > 44) f[f[12] == 0x08 ? 44 : 16] ^= 0x80;
      break;
  }
  if (f.empty()) f.push_back(0);
  return f;
}

/// Calls `f(address)` for every register of the board (channel 0), every channel register of
/// channels 1-9 and every counter (0x4100-0x4117): the addresses a whole-board comparison reads.
template <class F>
void forEveryRegisterAddress(F&& f) {
  for (std::uint16_t a = 0; a < 16; ++a) f(a);
  for (std::uint16_t ch = 1; ch <= 9; ++ch) {
    for (std::uint16_t off = 0; off < 16; ++off) f(static_cast<std::uint16_t>(ch << 4 | off));
  }
  for (std::uint16_t k = 0; k < 24; ++k) f(static_cast<std::uint16_t>(0x4100 + k));
}

}  // namespace petmoco::test
