// SPDX-License-Identifier: MIT
// Ethernet II / IPv4 / UDP / ICMP / ARP frames as a simulated wire carries them (no FCS): build
// them for a simulated board and pick replies apart. Big-endian fields, explicit byte offsets.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "petmoco/proto/internet_checksum.hpp"
#include "petmoco/proto/packet.hpp"

namespace petmoco::simnet {

using Mac = std::array<std::uint8_t, 6>;

/// An IPv4 address in network order as a 32-bit value (a.b.c.d = 0xaabbccdd).
using Ip4 = std::uint32_t;

constexpr Ip4 ip4(int a, int b, int c, int d) {
  return (static_cast<Ip4>(a & 0xFF) << 24) | (static_cast<Ip4>(b & 0xFF) << 16) |
         (static_cast<Ip4>(c & 0xFF) << 8) | static_cast<Ip4>(d & 0xFF);
}

using proto::boardMac;  ///< FA:61:0E:13:94:0N
inline constexpr Mac kBroadcastMac{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};

using proto::internetChecksum;
using proto::onesComplementSum;

inline void put16(std::vector<std::uint8_t>& f, std::size_t at, std::uint32_t v) {
  f[at] = static_cast<std::uint8_t>(v >> 8);
  f[at + 1] = static_cast<std::uint8_t>(v);
}
inline void put32(std::vector<std::uint8_t>& f, std::size_t at, std::uint32_t v) {
  put16(f, at, v >> 16);
  put16(f, at + 2, v & 0xFFFF);
}
inline std::uint32_t get16(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0] << 8 | p[1]);
}
inline std::uint32_t get32(const std::uint8_t* p) { return get16(p) << 16 | get16(p + 2); }

/// The Ethernet header: destination, source, EtherType (or length).
inline std::vector<std::uint8_t> ethHeader(const Mac& dst, const Mac& src, std::uint16_t type) {
  std::vector<std::uint8_t> f(14);
  for (int i = 0; i < 6; ++i) {
    f[static_cast<std::size_t>(i)] = dst[static_cast<std::size_t>(i)];
    f[static_cast<std::size_t>(6 + i)] = src[static_cast<std::size_t>(i)];
  }
  put16(f, 12, type);
  return f;
}

/// An IPv4 frame (IHL 5, DF, TTL 64) carrying `payload` with protocol `proto`.
inline std::vector<std::uint8_t> ipv4Frame(const Mac& dst, const Mac& src, Ip4 ip_src, Ip4 ip_dst,
                                           std::uint8_t proto,
                                           const std::vector<std::uint8_t>& payload) {
  auto f = ethHeader(dst, src, 0x0800);
  f.resize(34);
  f[14] = 0x45;
  put16(f, 16, static_cast<std::uint32_t>(20 + payload.size()));
  put16(f, 20, 0x4000);
  f[22] = 64;
  f[23] = proto;
  put32(f, 26, ip_src);
  put32(f, 30, ip_dst);
  put16(f, 24, internetChecksum(f.data() + 14, 20));
  f.insert(f.end(), payload.begin(), payload.end());
  return f;
}

/// A UDP datagram in an IPv4 frame, with its checksum (or 0 when `checksum` is false).
inline std::vector<std::uint8_t> udpFrame(const Mac& dst, const Mac& src, Ip4 ip_src, Ip4 ip_dst,
                                          std::uint16_t sport, std::uint16_t dport,
                                          const std::vector<std::uint8_t>& data,
                                          bool checksum = true) {
  std::vector<std::uint8_t> udp(8 + data.size());
  put16(udp, 0, sport);
  put16(udp, 2, dport);
  put16(udp, 4, static_cast<std::uint32_t>(udp.size()));
  std::copy(data.begin(), data.end(), udp.begin() + 8);
  if (checksum) {
    std::uint32_t pseudo = (ip_src >> 16) + (ip_src & 0xFFFF) + (ip_dst >> 16) + (ip_dst & 0xFFFF) +
                           17 + static_cast<std::uint32_t>(udp.size());
    std::uint16_t c = internetChecksum(udp.data(), udp.size(), pseudo);
    put16(udp, 6, c == 0 ? 0xFFFF : c);
  }
  return ipv4Frame(dst, src, ip_src, ip_dst, 17, udp);
}

/// An ICMP echo request with `data` (identifier, sequence number).
inline std::vector<std::uint8_t> pingFrame(const Mac& dst, const Mac& src, Ip4 ip_src, Ip4 ip_dst,
                                           std::uint16_t id, std::uint16_t seq,
                                           const std::vector<std::uint8_t>& data) {
  std::vector<std::uint8_t> icmp(8 + data.size());
  icmp[0] = 8;
  put16(icmp, 4, id);
  put16(icmp, 6, seq);
  std::copy(data.begin(), data.end(), icmp.begin() + 8);
  put16(icmp, 2, internetChecksum(icmp.data(), icmp.size()));
  return ipv4Frame(dst, src, ip_src, ip_dst, 1, icmp);
}

/// An ARP request (who has `target_ip`? tell sender).
inline std::vector<std::uint8_t> arpRequest(const Mac& src, Ip4 sender_ip, Ip4 target_ip) {
  auto f = ethHeader(kBroadcastMac, src, 0x0806);
  f.resize(42);
  put16(f, 14, 1);
  put16(f, 16, 0x0800);
  f[18] = 6;
  f[19] = 4;
  put16(f, 20, 1);
  for (int i = 0; i < 6; ++i)
    f[static_cast<std::size_t>(22 + i)] = src[static_cast<std::size_t>(i)];
  put32(f, 28, sender_ip);
  put32(f, 38, target_ip);
  return f;
}

/// A frame padded with zeros to the 60-byte Ethernet minimum (as a MAC delivers it).
inline std::vector<std::uint8_t> padded(std::vector<std::uint8_t> f) {
  if (f.size() < 60) f.resize(60, 0);
  return f;
}

/// The UDP payload of an IPv4/UDP frame, or an empty vector if the frame is not one.
inline std::vector<std::uint8_t> udpPayload(const std::vector<std::uint8_t>& f) {
  if (f.size() < 42 || get16(&f[12]) != 0x0800 || f[23] != 17) return {};
  const std::size_t ulen = get16(&f[38]);
  if (ulen < 8 || 34 + ulen > f.size()) return {};
  return std::vector<std::uint8_t>(f.begin() + 42,
                                   f.begin() + static_cast<std::ptrdiff_t>(34 + ulen));
}

}  // namespace petmoco::simnet
