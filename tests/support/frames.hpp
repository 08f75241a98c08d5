// SPDX-License-Identifier: MIT
// Test frame builders (Ethernet, IPv4, UDP, ARP, ICMP) written independently of the board model.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "petmoco/proto/packet.hpp"

namespace petmoco::test {

using Bytes = std::vector<std::uint8_t>;
using Mac = std::array<std::uint8_t, 6>;
using Ip = std::array<std::uint8_t, 4>;

inline constexpr Mac kHostMac{0x02, 0x11, 0x22, 0x33, 0x44, 0x55};
inline constexpr Mac kBroadcastMac{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};
inline constexpr Ip kHostIp{169, 254, 10, 1};
inline constexpr Ip kBoardIp{169, 254, 0, 100};
inline constexpr std::uint16_t kHostPort = 50123;

/// FA:61:0E:13:94:0N, as the Rev 7 firmware sets MARL/MARM/MARH.
inline Mac boardMacOf(int id) {
  return Mac{0xFA, 0x61, 0x0E, 0x13, 0x94, static_cast<std::uint8_t>(id)};
}

/// IPADDR register value of an address: first octet in [7:0] (Rev 7 firmware, EthernetIO.v).
inline std::uint32_t ipReg(const Ip& ip) {
  std::uint32_t v = 0;
  for (int k = 3; k >= 0; --k) v = (v << 8) | ip[static_cast<std::size_t>(k)];
  return v;
}

/// RFC 1071 Internet checksum of bytes [off, off+n) plus `extra` (already-summed 16-bit words):
/// the complement of the one's-complement sum. Deliberately not proto::internetChecksum: these
/// builders are an independent oracle for the model and the RTL, which use that one.
inline std::uint16_t inetChecksum(const Bytes& b, std::size_t off, std::size_t n,
                                  std::uint64_t extra = 0) {
  std::uint64_t sum = extra;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t byte = b[off + i];
    sum += (i % 2 == 0) ? (byte << 8) : byte;
  }
  while (sum > 0xFFFF) sum = (sum >> 16) + (sum & 0xFFFF);
  return static_cast<std::uint16_t>(~sum & 0xFFFF);
}

inline void append16(Bytes& b, unsigned v) {
  b.push_back(static_cast<std::uint8_t>((v >> 8) & 0xFF));
  b.push_back(static_cast<std::uint8_t>(v & 0xFF));
}
inline void appendAll(Bytes& b, const Bytes& tail) { b.insert(b.end(), tail.begin(), tail.end()); }
template <std::size_t N>
void appendArr(Bytes& b, const std::array<std::uint8_t, N>& a) {
  b.insert(b.end(), a.begin(), a.end());
}

inline Bytes ethernet(const Mac& dst, const Mac& src, unsigned type, const Bytes& payload) {
  Bytes f;
  appendArr(f, dst);
  appendArr(f, src);
  append16(f, type);
  appendAll(f, payload);
  return f;
}

/// Pads a frame with zeros to the Ethernet minimum of 60 bytes (without FCS).
inline Bytes pad60(Bytes f) {
  if (f.size() < 60) f.resize(60, 0);
  return f;
}

struct IpOpts {
  unsigned id = 0;
  unsigned flags_frag = 0x4000;  ///< DF
  unsigned ttl = 64;
  unsigned version_ihl = 0x45;
  int total_len_delta = 0;  ///< added to the true total length (to make bad headers)
  bool bad_checksum = false;
};

/// IPv4 header (20 bytes, checksum computed) followed by the payload.
inline Bytes ipv4(const Ip& src, const Ip& dst, unsigned protocol, const Bytes& payload,
                  const IpOpts& o = {}) {
  Bytes p;
  p.push_back(static_cast<std::uint8_t>(o.version_ihl));
  p.push_back(0);
  append16(p, static_cast<unsigned>(static_cast<int>(20 + payload.size()) + o.total_len_delta));
  append16(p, o.id);
  append16(p, o.flags_frag);
  p.push_back(static_cast<std::uint8_t>(o.ttl));
  p.push_back(static_cast<std::uint8_t>(protocol));
  append16(p, 0);
  appendArr(p, src);
  appendArr(p, dst);
  std::uint16_t ck = inetChecksum(p, 0, 20);
  if (o.bad_checksum) ck = static_cast<std::uint16_t>(ck ^ 0x0100);
  p[10] = static_cast<std::uint8_t>(ck >> 8);
  p[11] = static_cast<std::uint8_t>(ck);
  appendAll(p, payload);
  return p;
}

/// UDP header + payload; checksum with the pseudo-header if `with_checksum`, else 0.
inline Bytes udp(const Ip& src, const Ip& dst, unsigned sport, unsigned dport, const Bytes& payload,
                 bool with_checksum = false) {
  Bytes u;
  append16(u, sport);
  append16(u, dport);
  append16(u, static_cast<unsigned>(8 + payload.size()));
  append16(u, 0);
  appendAll(u, payload);
  if (with_checksum) {
    std::uint64_t pseudo = 0;
    for (int k = 0; k < 4; k += 2) {
      pseudo += static_cast<std::uint64_t>(src[static_cast<std::size_t>(k)] << 8 |
                                           src[static_cast<std::size_t>(k + 1)]);
      pseudo += static_cast<std::uint64_t>(dst[static_cast<std::size_t>(k)] << 8 |
                                           dst[static_cast<std::size_t>(k + 1)]);
    }
    pseudo += 17 + u.size();
    std::uint16_t ck = inetChecksum(u, 0, u.size(), pseudo);
    if (ck == 0) ck = 0xFFFF;
    u[6] = static_cast<std::uint8_t>(ck >> 8);
    u[7] = static_cast<std::uint8_t>(ck);
  }
  return u;
}

/// A whole UDP frame from the host to the board (padded to 60 bytes as a MAC would deliver it).
inline Bytes udpFrame(const Bytes& payload, const Mac& dst_mac, const Ip& dst_ip,
                      unsigned dport = proto::kUdpPort, bool with_checksum = false) {
  IpOpts o;
  o.id = 0x1234;
  o.flags_frag = 0;
  o.ttl = 128;
  return pad60(ethernet(dst_mac, kHostMac, 0x0800,
                        ipv4(kHostIp, dst_ip, 17,
                             udp(kHostIp, dst_ip, kHostPort, dport, payload, with_checksum), o)));
}

/// ARP request (28 bytes of ARP) for `target`, from the host, padded to 60 bytes.
inline Bytes arpRequest(const Ip& target, const Mac& dst_mac = kBroadcastMac, unsigned oper = 1) {
  Bytes a;
  append16(a, 1);
  append16(a, 0x0800);
  a.push_back(6);
  a.push_back(4);
  append16(a, oper);
  appendArr(a, kHostMac);
  appendArr(a, kHostIp);
  appendArr(a, Mac{0, 0, 0, 0, 0, 0});
  appendArr(a, target);
  return pad60(ethernet(dst_mac, kHostMac, 0x0806, a));
}

/// ICMP message (type, code, checksum computed, id, seq, data).
inline Bytes icmp(unsigned type, unsigned code, unsigned id, unsigned seq, const Bytes& data) {
  Bytes m;
  m.push_back(static_cast<std::uint8_t>(type));
  m.push_back(static_cast<std::uint8_t>(code));
  append16(m, 0);
  append16(m, id);
  append16(m, seq);
  appendAll(m, data);
  const std::uint16_t ck = inetChecksum(m, 0, m.size());
  m[2] = static_cast<std::uint8_t>(ck >> 8);
  m[3] = static_cast<std::uint8_t>(ck);
  return m;
}

// 1394 requests (FwCtrl + packet) with the proto codec.
inline proto::RequestHeader reqHeader(unsigned node, unsigned addr, unsigned tl = 7,
                                      unsigned flags = 0, unsigned gen = 0) {
  proto::RequestHeader h;
  h.fw_flags = static_cast<std::uint8_t>(flags);
  h.bus_generation = static_cast<std::uint8_t>(gen);
  h.node = static_cast<std::uint8_t>(node);
  h.tl = static_cast<std::uint8_t>(tl);
  h.address = addr;
  return h;
}
inline Bytes quadRead(const proto::RequestHeader& h) {
  Bytes b(64);
  b.resize(proto::encodeQuadRead(b.data(), b.size(), h).size);
  return b;
}
inline Bytes quadWrite(const proto::RequestHeader& h, std::uint32_t v) {
  Bytes b(64);
  b.resize(proto::encodeQuadWrite(b.data(), b.size(), h, v).size);
  return b;
}
inline Bytes blockRead(const proto::RequestHeader& h, std::size_t nbytes) {
  Bytes b(64);
  b.resize(proto::encodeBlockRead(b.data(), b.size(), h, nbytes).size);
  return b;
}
inline Bytes blockWrite(const proto::RequestHeader& h, const std::vector<std::uint32_t>& q) {
  Bytes b(64 + 4 * q.size());
  b.resize(proto::encodeBlockWriteQuadlets(b.data(), b.size(), h, q.data(), q.size()).size);
  return b;
}

}  // namespace petmoco::test
