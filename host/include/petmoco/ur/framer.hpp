// SPDX-License-Identifier: MIT
// Cuts the port-30003 byte stream into packets strictly by the 4-byte length field, with resync.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "petmoco/proto/bytes.hpp"
#include "petmoco/ur/rt_packet.hpp"

namespace petmoco::ur {

/// Framer counters (monotonic).
struct FramerCounters {
  std::uint64_t packets = 0;         ///< Packets cut.
  std::uint64_t resyncs = 0;         ///< Times the framer lost and re-found the packet boundary.
  std::uint64_t garbage_bytes = 0;   ///< Bytes skipped while resynchronising.
  std::uint64_t overflow_bytes = 0;  ///< Bytes refused because the buffer was full.
};

/// Accumulates stream bytes in a fixed buffer and cuts packets by their length field. A length is
/// accepted only if it is a known size (the configured version's, or, once a packet has been seen,
/// the detected one's) and the time field after it is plausible (finite, >= 0, within -1 s/+1 h
/// of the last packet's). Anything else is garbage: the framer skips a byte at a time and, while
/// resynchronising, accepts a candidate only if also the bytes after it start another valid
/// packet (or the buffer ends exactly at its end). Never allocates or throws.
class RtFramer {
 public:
  /// Buffer size: room for three of the largest packets.
  static constexpr std::size_t kCapacity = 4096;

  /// `expected` = kUnknown detects the version from the first packet.
  explicit RtFramer(RtVersion expected = RtVersion::kUnknown) noexcept : expected_(expected) {}

  /// Forgets buffered bytes and the detected version (after a reconnect); counters stay.
  void reset() noexcept;

  /// Copies up to `n` bytes into the buffer; returns how many were taken.
  std::size_t push(const std::uint8_t* data, std::size_t n) noexcept;
  /// For reading straight from a socket: a writable area at the end of the buffer...
  std::uint8_t* writePtr() noexcept;
  std::size_t writable() noexcept;
  /// ...and how many bytes were written into it.
  void commit(std::size_t n) noexcept;

  /// Cuts the next complete packet; `packet` points into the buffer and stays valid until the
  /// next push/writePtr/commit. False when no complete packet is buffered.
  bool next(proto::ByteView& packet) noexcept;

  /// The version detected (or configured); kUnknown before the first packet.
  RtVersion version() const noexcept {
    return expected_ != RtVersion::kUnknown ? expected_ : detected_;
  }
  const FramerCounters& counters() const noexcept { return counters_; }
  std::size_t buffered() const noexcept { return tail_ - head_; }

 private:
  bool acceptableSize(std::uint32_t size) const noexcept;
  void compact() noexcept;

  RtVersion expected_;
  RtVersion detected_ = RtVersion::kUnknown;
  bool resyncing_ = false;
  bool has_time_ = false;
  double last_time_ = 0.0;
  std::size_t head_ = 0;
  std::size_t tail_ = 0;
  FramerCounters counters_{};
  std::array<std::uint8_t, kCapacity> buf_{};
};

}  // namespace petmoco::ur
