// SPDX-License-Identifier: MIT
// Big-endian loads and stores over raw bytes, and a small read-only byte span (C++17).
#pragma once

#include <cstddef>
#include <cstdint>

namespace petmoco::proto {

/// A read-only view of `size` bytes at `data` (the bytes stay owned by the caller).
struct ByteView {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

/// Reads a big-endian 16-bit value.
constexpr std::uint16_t loadBe16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}

/// Reads a big-endian 32-bit value (a 1394 quadlet as it is on the wire).
constexpr std::uint32_t loadBe32(const std::uint8_t* p) noexcept {
  return (static_cast<std::uint32_t>(p[0]) << 24) | (static_cast<std::uint32_t>(p[1]) << 16) |
         (static_cast<std::uint32_t>(p[2]) << 8) | static_cast<std::uint32_t>(p[3]);
}

/// Writes `v` big-endian.
constexpr void storeBe16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v >> 8);
  p[1] = static_cast<std::uint8_t>(v);
}

/// Writes `v` big-endian.
constexpr void storeBe32(std::uint8_t* p, std::uint32_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v >> 24);
  p[1] = static_cast<std::uint8_t>(v >> 16);
  p[2] = static_cast<std::uint8_t>(v >> 8);
  p[3] = static_cast<std::uint8_t>(v);
}

}  // namespace petmoco::proto
