// SPDX-License-Identifier: MIT
// Datagram transports for the board protocol: the interface, and an in-process transport that hands
// requests to a simulated board without sockets (lock-step co-simulation).
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>

#include "petmoco/proto/packet.hpp"

namespace petmoco::net {

using Clock = std::chrono::steady_clock;

/// An IPv4 endpoint in host byte order (0 when unknown, e.g. in-process).
struct Endpoint {
  std::uint32_t ip = 0;
  std::uint16_t port = 0;
};

/// Where a request goes: the board's unicast address or the (dVRK-derived) broadcast address.
enum class Destination : std::uint8_t { kUnicast, kBroadcast };

enum class RecvStatus : std::uint8_t { kOk, kTimeout, kError };

struct RecvResult {
  RecvStatus status = RecvStatus::kTimeout;
  std::size_t size = 0;    ///< the datagram's full size (may exceed the buffer: see truncated)
  bool truncated = false;  ///< the datagram was larger than the buffer; only `capacity` bytes kept
  Endpoint from;
};

/// Moves whole datagrams. Implementations never throw from send/receive and do not allocate there.
class Transport {
 public:
  virtual ~Transport() = default;
  /// Sends one datagram; false if it could not be handed to the network.
  virtual bool send(const std::uint8_t* data, std::size_t size, Destination dest) noexcept = 0;
  /// Returns the next datagram, waiting at most `timeout`. kTimeout means nothing arrived in that
  /// time, or (in-process) that nothing can arrive before more is sent.
  virtual RecvResult receive(std::uint8_t* buffer, std::size_t capacity,
                             std::chrono::nanoseconds timeout) noexcept = 0;
};

/// Where a simulated board writes its reply to one request.
struct ReplyBuffer {
  std::uint8_t* data = nullptr;
  std::size_t capacity = 0;
  std::size_t size = 0;  ///< bytes written; 0 = no reply (writes, other nodes, dropped packets)
};

/// A simulated board (reference model, RTL harness, test responder) behind an InProcessTransport.
class DatagramHandler {
 public:
  virtual ~DatagramHandler() = default;
  /// Handles one request datagram and writes at most one reply into `reply`.
  virtual void handle(const std::uint8_t* request, std::size_t size, Destination dest,
                      ReplyBuffer& reply) noexcept = 0;
};

/// Hands each sent datagram to a DatagramHandler synchronously and queues its reply for receive().
/// No sockets, no threads, no allocation after construction; receive() never waits.
class InProcessTransport final : public Transport {
 public:
  static constexpr std::size_t kQueueDepth = 16;

  explicit InProcessTransport(DatagramHandler& handler) noexcept : handler_(handler) {}

  bool send(const std::uint8_t* data, std::size_t size, Destination dest) noexcept override;
  RecvResult receive(std::uint8_t* buffer, std::size_t capacity,
                     std::chrono::nanoseconds timeout) noexcept override;

  /// Queues a datagram as if the board had sent it (tests: stale or unsolicited replies).
  /// False if the queue is full or the datagram too large.
  bool inject(const std::uint8_t* data, std::size_t size) noexcept;
  std::size_t queued() const noexcept { return count_; }
  /// Replies lost because the queue was full.
  std::uint64_t overflows() const noexcept { return overflows_; }

 private:
  struct Slot {
    std::array<std::uint8_t, proto::kMaxDatagramSize> bytes;
    std::size_t size;
  };
  DatagramHandler& handler_;
  std::array<Slot, kQueueDepth> queue_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  std::uint64_t overflows_ = 0;
  std::array<std::uint8_t, proto::kMaxDatagramSize> scratch_{};
};

}  // namespace petmoco::net
