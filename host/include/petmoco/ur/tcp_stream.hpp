// SPDX-License-Identifier: MIT
// TcpStream: a ByteStream over a non-blocking TCP socket (TCP_NODELAY), and a one-shot script
// upload to a URScript port.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>

#include "petmoco/ur/byte_stream.hpp"

namespace petmoco::ur {

class TcpStream final : public ByteStream {
 public:
  TcpStream() = default;
  ~TcpStream() override;
  TcpStream(const TcpStream&) = delete;
  TcpStream& operator=(const TcpStream&) = delete;

  /// Opens the connection (IPv4 address or name).
  /// @throws NetworkError if the host does not resolve or the connection is refused.
  /// @throws TimeoutError if it is not established within `timeout`.
  void connect(const std::string& host, std::uint16_t port, std::chrono::milliseconds timeout);
  void close() noexcept;

  long read(std::uint8_t* buf, std::size_t capacity,
            std::chrono::microseconds timeout) noexcept override;
  bool write(const std::uint8_t* data, std::size_t n) noexcept override;
  bool isOpen() const noexcept override { return fd_ >= 0; }
  /// Bytes queued but not yet accepted by the socket.
  std::size_t pending() const noexcept { return pending_len_; }

 private:
  bool flush() noexcept;
  int fd_ = -1;
  std::array<std::uint8_t, 16384> pending_{};
  std::size_t pending_len_ = 0;
};

/// Connects to a URScript port (30001/30002/30003), sends `program` and closes (after the bytes
/// are written). Set-up only. @throws NetworkError, TimeoutError as TcpStream::connect, and
/// NetworkError if the program cannot be written within `timeout`.
void sendProgram(const std::string& host, std::uint16_t port, std::string_view program,
                 std::chrono::milliseconds timeout);

}  // namespace petmoco::ur
