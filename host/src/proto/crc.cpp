// SPDX-License-Identifier: MIT
// IEEE-1394 CRC-32 (MSB first, polynomial 0x04C11DB7), slicing-by-8 with tables built at compile
// time (eight bytes per step; the byte-wise loop handles the tail).
#include "petmoco/proto/crc.hpp"

#include <array>

#include "petmoco/proto/bytes.hpp"

namespace petmoco::proto {

namespace {

constexpr std::uint32_t kPolynomial = 0x04C11DB7u;

using Tables = std::array<std::array<std::uint32_t, 256>, 8>;

// tables[0][i]: CRC register after shifting byte i in; tables[k][i]: the same followed by k zero
// bytes, so that eight bytes can be folded in with eight independent lookups.
constexpr Tables makeTables() {
  Tables t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t r = i << 24;
    for (int bit = 0; bit < 8; ++bit) r = (r & 0x80000000u) ? (r << 1) ^ kPolynomial : (r << 1);
    t[0][i] = r;
  }
  for (std::size_t k = 1; k < 8; ++k) {
    for (std::size_t i = 0; i < 256; ++i) {
      const std::uint32_t prev = t[k - 1][i];
      t[k][i] = (prev << 8) ^ t[0][prev >> 24];
    }
  }
  return t;
}

constexpr Tables kTables = makeTables();

}  // namespace

std::uint32_t crc1394(const std::uint8_t* data, std::size_t size) noexcept {
  std::uint32_t crc = 0xFFFFFFFFu;
  const auto& t = kTables;
  while (size >= 8) {
    const std::uint32_t a = crc ^ loadBe32(data);
    const std::uint32_t b = loadBe32(data + 4);
    crc = t[7][a >> 24] ^ t[6][(a >> 16) & 0xFF] ^ t[5][(a >> 8) & 0xFF] ^ t[4][a & 0xFF] ^
          t[3][b >> 24] ^ t[2][(b >> 16) & 0xFF] ^ t[1][(b >> 8) & 0xFF] ^ t[0][b & 0xFF];
    data += 8;
    size -= 8;
  }
  while (size-- > 0) crc = (crc << 8) ^ t[0][((crc >> 24) ^ *data++) & 0xFFu];
  return crc ^ 0xFFFFFFFFu;
}

}  // namespace petmoco::proto
