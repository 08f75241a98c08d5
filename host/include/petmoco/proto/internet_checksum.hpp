// SPDX-License-Identifier: MIT
// The Internet checksum of IPv4, ICMP and UDP (RFC 1071): the one owner of it for the board's
// reference model, the simulated wire, the Ethernet-chip model and the tests.
#pragma once

#include <cstddef>
#include <cstdint>

namespace petmoco::proto {

/// One's-complement sum of `n` bytes read as big-endian 16-bit words (an odd last byte is the
/// high half of a word padded with 0), added to `initial` (e.g. a pseudo-header's words), folded
/// to 16 bits. A received header or segment is intact when the sum over it, checksum field
/// included, is 0xFFFF.
constexpr std::uint16_t onesComplementSum(const std::uint8_t* p, std::size_t n,
                                          std::uint32_t initial = 0) noexcept {
  std::uint64_t sum = initial;
  for (std::size_t i = 0; i + 1 < n; i += 2) {
    sum += static_cast<std::uint32_t>(p[i]) << 8 | p[i + 1];
  }
  if (n % 2 != 0) sum += static_cast<std::uint32_t>(p[n - 1]) << 8;
  while (sum >> 16) sum = (sum & 0xFFFFu) + (sum >> 16);
  return static_cast<std::uint16_t>(sum);
}

/// The value of a checksum field: the complement of onesComplementSum over the bytes with the
/// field set to 0.
constexpr std::uint16_t internetChecksum(const std::uint8_t* p, std::size_t n,
                                         std::uint32_t initial = 0) noexcept {
  return static_cast<std::uint16_t>(~onesComplementSum(p, n, initial));
}

/// The sum of the UDP pseudo-header (source and destination IPv4 address as they stand on the
/// wire, protocol 17, UDP length), to pass as `initial`.
constexpr std::uint32_t udpPseudoHeaderSum(const std::uint8_t* ip_addresses_wire,
                                           std::size_t udp_length) noexcept {
  return onesComplementSum(ip_addresses_wire, 8) + 17u + static_cast<std::uint32_t>(udp_length);
}

}  // namespace petmoco::proto
