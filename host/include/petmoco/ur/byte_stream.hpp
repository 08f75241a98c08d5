// SPDX-License-Identifier: MIT
// ByteStream: the transport under the RTDE client (a TCP socket, or the simulator in-process).
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>

namespace petmoco::ur {

/// A reliable, ordered byte stream. read() and write() are on the per-cycle path of the clients
/// built on it: implementations must not allocate, lock or throw there.
class ByteStream {
 public:
  virtual ~ByteStream() = default;
  /// Reads what is available into `buf`, waiting at most `timeout` for the first byte. Returns the
  /// number of bytes read (> 0), 0 when nothing arrived in time, -1 when the stream is closed.
  virtual long read(std::uint8_t* buf, std::size_t capacity,
                    std::chrono::microseconds timeout) noexcept = 0;
  /// Queues `n` bytes and sends what the peer accepts now; the rest goes first next time. False
  /// if the stream is closed or the bytes do not fit in the queue (nothing queued then).
  virtual bool write(const std::uint8_t* data, std::size_t n) noexcept = 0;
  virtual bool isOpen() const noexcept = 0;
};

}  // namespace petmoco::ur
