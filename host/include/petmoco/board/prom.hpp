// SPDX-License-Identifier: MIT
// The M25P16 configuration PROM of a board, through its PROM registers, with the stock dVRK host's
// sequences (docs/prom.md): ID, status, sector erase, page program by block write, read. The same
// requests as mechatronics-software's PromGetId/PromGetStatus/PromSectorErase/PromProgramPage/
// PromReadData, so a board that serves this also serves pgm1394.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "petmoco/board/mcs.hpp"
#include "petmoco/net/client.hpp"

namespace petmoco::board {

inline constexpr std::uint16_t kPromCommand = 0x0008;  ///< write: command; read: status
inline constexpr std::uint16_t kPromResult = 0x0009;
inline constexpr std::uint16_t kPromBuffer = 0x2000;
inline constexpr std::uint32_t kM25p16Id = 0x202015;
inline constexpr std::size_t kPromPage = 256;
inline constexpr std::size_t kPromSector = std::size_t{64} * 1024u;
inline constexpr std::size_t kPromSize = std::size_t{2} * 1024u * 1024u;

/// Progress of program(): phase ("erase", "program", "verify"), bytes done, bytes in the phase.
using PromProgress = std::function<void(const char* phase, std::size_t done, std::size_t total)>;

class Prom {
 public:
  /// `node`: the board's node (board id). `poll_limit` bounds every wait loop (status polls).
  Prom(net::Client& client, std::uint8_t node, int poll_limit = 200000);

  /// RDID. @throws TimeoutError, ProtocolError, NetworkError (as every call below).
  std::uint32_t readId();
  /// RDSR: the flash's status register (bit 0 write in progress, bit 1 write enable latch).
  std::uint8_t readStatus();
  /// WREN, SE, then RDSR until it reads 0. @throws ConfigError if addr is outside the flash.
  void eraseSector(std::uint32_t addr);
  /// WREN, one block write of the page-program command and the data, the interface's result
  /// checked, then RDSR until WIP clears. `n` (1..256, a multiple of 4) bytes must stay in one
  /// page.
  /// @throws ConfigError for a bad size or range; ProtocolError if the interface reports an error
  /// or sent another number of quadlets.
  void programPage(std::uint32_t addr, const std::uint8_t* bytes, std::size_t n);
  /// READ, 256 bytes at a time, through the buffer. @throws ConfigError outside the flash.
  std::vector<std::uint8_t> read(std::uint32_t addr, std::size_t n);

  /// Erases the sectors `image` touches, programs it (pages of 256 bytes, the image padded with
  /// 0xFF to whole quadlets and to its pages' bounds), reads it back and compares.
  /// @throws ConfigError if the image does not fit; ProtocolError on a verify mismatch (the first
  /// differing address), or as the calls above.
  void program(const PromImage& image, const PromProgress& progress = {});

 private:
  void command(std::uint32_t value);
  std::uint32_t readReg(std::uint16_t addr);
  void waitIdle(const char* what);

  net::Client& client_;
  std::uint8_t node_;
  int poll_limit_;
};

}  // namespace petmoco::board
