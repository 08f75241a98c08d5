// SPDX-License-Identifier: MIT
// Test helpers: datagrams as the stock dVRK host builds them (jhu-cisst/mechatronics-software,
// EthUdpPort / EthBasePort, as docs/protocol.md describes them), written here from that
// description and not with petmoco::proto, so that the tests check the board against the host and
// not against petmoco's own codec.
#pragma once

#include <cstdint>
#include <vector>

namespace petmoco::test {

/// The IEEE-1394 CRC as docs/protocol.md defines it (CRC-32/BZIP2: MSB first, polynomial
/// 0x04C11DB7, init and final XOR all ones), bit by bit.
inline std::uint32_t crc1394(const std::vector<std::uint8_t>& bytes) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::uint8_t b : bytes) {
    crc ^= static_cast<std::uint32_t>(b) << 24;
    for (int i = 0; i < 8; ++i) crc = (crc & 0x80000000u) ? (crc << 1) ^ 0x04C11DB7u : crc << 1;
  }
  return ~crc;
}

inline void putBe(std::vector<std::uint8_t>& v, std::uint32_t q) {
  for (int s = 24; s >= 0; s -= 8) v.push_back(static_cast<std::uint8_t>(q >> s));
}
inline std::uint32_t getBe(const std::vector<std::uint8_t>& v, std::size_t at) {
  return static_cast<std::uint32_t>(v[at]) << 24 | static_cast<std::uint32_t>(v[at + 1]) << 16 |
         static_cast<std::uint32_t>(v[at + 2]) << 8 | v[at + 3];
}

/// A stock-host request (EthUdpPort): FwCtrl, then q0 = (0xFFC0 | node) << 16 | tl << 10 |
/// tcode << 4, q1 = 0xFFD0 << 16 (source node 16, address bits 47:32 zero), q2 = address,
/// [q3 = data], header CRC over the quadlets before it.
inline std::vector<std::uint8_t> request(std::uint8_t flags, std::uint8_t node, std::uint8_t tl,
                                         std::uint32_t tcode, std::uint32_t addr,
                                         const std::uint32_t* data) {
  std::vector<std::uint8_t> q;
  putBe(q, (0xFFC0u | node) << 16 | static_cast<std::uint32_t>(tl) << 10 | tcode << 4);
  putBe(q, 0xFFD0u << 16);
  putBe(q, addr);
  if (data != nullptr) putBe(q, *data);
  const std::uint32_t crc = crc1394(q);
  std::vector<std::uint8_t> d{flags, 0};  // FwCtrl: flags, host bus generation 0
  for (std::uint8_t b : q) d.push_back(b);
  putBe(d, crc);
  return d;
}
inline std::vector<std::uint8_t> qread(std::uint8_t flags, std::uint8_t node, std::uint8_t tl,
                                       std::uint32_t addr) {
  return request(flags, node, tl, 4, addr, nullptr);
}
inline std::vector<std::uint8_t> qwrite(std::uint8_t flags, std::uint8_t node, std::uint8_t tl,
                                        std::uint32_t addr, std::uint32_t value) {
  return request(flags, node, tl, 0, addr, &value);
}
/// BREAD: q3 = nbytes << 16, then the header CRC (22 bytes on the wire).
inline std::vector<std::uint8_t> bread(std::uint8_t flags, std::uint8_t node, std::uint8_t tl,
                                       std::uint32_t addr, std::uint32_t nquads) {
  const std::uint32_t len = (4 * nquads) << 16;
  return request(flags, node, tl, 5, addr, &len);
}
/// BWRITE: q3 = nbytes << 16, the header CRC, the data quadlets and their CRC.
inline std::vector<std::uint8_t> bwrite(std::uint8_t flags, std::uint8_t node, std::uint8_t tl,
                                        std::uint32_t addr,
                                        const std::vector<std::uint32_t>& data) {
  const std::uint32_t len = static_cast<std::uint32_t>(4 * data.size()) << 16;
  std::vector<std::uint8_t> d = request(flags, node, tl, 1, addr, &len);
  std::vector<std::uint8_t> payload;
  for (std::uint32_t q : data) putBe(payload, q);
  d.insert(d.end(), payload.begin(), payload.end());
  putBe(d, crc1394(payload));
  return d;
}

}  // namespace petmoco::test
