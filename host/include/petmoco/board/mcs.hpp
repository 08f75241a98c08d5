// SPDX-License-Identifier: MIT
// PROM images as .mcs files: Intel HEX as Xilinx promgen writes it for an SPI flash
// (`promgen -p mcs -spi`, docs/prom.md): 16 data bytes per data record (type 00), an extended
// linear address record (type 04) before the first record of each 64 KiB segment, one
// end-of-file record (type 01), upper-case hex, CR LF line ends. The bytes are the flash's bytes in
// address order (-spi: no bit swapping).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace petmoco::board {

/// A contiguous image: `bytes` from flash address `base` on.
struct PromImage {
  std::uint32_t base = 0;
  std::vector<std::uint8_t> bytes;
};

/// The .mcs text of `image`.
/// @throws ConfigError if the image does not fit in 32-bit addresses.
std::string writeMcs(const PromImage& image);

/// Parses .mcs (or any Intel HEX with record types 00, 01, 02, 04): one contiguous image from the
/// lowest to the highest byte written, gaps (never written bytes) 0xFF as in an erased flash. LF or
/// CR LF line ends; blank lines are skipped.
/// @throws ProtocolError naming the line: not a record, bad hex, a length that does not match, a
/// bad checksum, an unknown record type, a byte written twice, data after the end-of-file record,
/// no end-of-file record, or an image over `max_bytes` (default 2 MiB, the M25P16).
PromImage readMcs(const std::string& text, std::size_t max_bytes = std::size_t{2} * 1024u * 1024u);

}  // namespace petmoco::board
