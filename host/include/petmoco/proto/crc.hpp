// SPDX-License-Identifier: MIT
// The IEEE-1394 CRC-32 exactly as the dVRK host computes it for its request packets.
#pragma once

#include <cstddef>
#include <cstdint>

namespace petmoco::proto {

/// IEEE-1394 CRC of `size` bytes in wire order. The dVRK host (EthBasePort) runs the reflected
/// CRC-32 table over bit-reversed bytes and bit-reverses the result; that equals the MSB-first
/// CRC-32 (polynomial 0x04C11DB7, initial value 0xFFFFFFFF, final XOR 0xFFFFFFFF, no reflection),
/// known as CRC-32/BZIP2 (check value 0xFC891918 for "123456789"). The value is stored big-endian.
std::uint32_t crc1394(const std::uint8_t* data, std::size_t size) noexcept;

}  // namespace petmoco::proto
