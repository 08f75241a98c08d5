// SPDX-License-Identifier: MIT
// A transport wrapper that injects loss, duplication, reordering, delay and corruption (tests).
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "petmoco/net/transport.hpp"

namespace petmoco::net {

/// Fault rates per datagram. The reply faults are mutually exclusive: one uniform draw per reply
/// picks at most one of them, so their rates must sum to at most 1.
struct FaultConfig {
  double drop_request = 0.0;     ///< request never reaches the board
  double drop_reply = 0.0;       ///< reply never reaches the client
  double duplicate_reply = 0.0;  ///< reply delivered twice in a row
  double reorder_reply = 0.0;    ///< reply held back and delivered right after the next reply
  double delay_reply = 0.0;      ///< reply delivered `delay` later
  double corrupt_reply = 0.0;    ///< one bit flipped in the 1394 packet part (not the extra data)
  std::chrono::microseconds delay{3000};
  std::uint64_t seed = 1;
};

/// What the wrapper did (compare with the client's counters).
struct FaultCounters {
  std::uint64_t requests = 0;  ///< requests passed to send()
  std::uint64_t requests_dropped = 0;
  std::uint64_t replies = 0;  ///< replies that came from the inner transport
  std::uint64_t replies_dropped = 0;
  std::uint64_t duplicated = 0;  ///< extra copies delivered
  std::uint64_t reordered = 0;   ///< held replies released after a later one
  std::uint64_t delayed = 0;
  std::uint64_t corrupted = 0;
};

class FaultInjectingTransport final : public Transport {
 public:
  static constexpr std::size_t kSlots = 32;  ///< held/duplicated/delayed replies in flight

  /// @throws ConfigError if a rate is outside [0, 1] or the reply rates sum above 1.
  FaultInjectingTransport(Transport& inner, const FaultConfig& config);

  bool send(const std::uint8_t* data, std::size_t size, Destination dest) noexcept override;
  RecvResult receive(std::uint8_t* buffer, std::size_t capacity,
                     std::chrono::nanoseconds timeout) noexcept override;

  const FaultCounters& counters() const noexcept { return counters_; }
  /// Replies still held (reordered with no later reply yet, or delayed and not yet due).
  std::size_t inFlight() const noexcept;

 private:
  enum class SlotState : std::uint8_t { kFree, kHeld, kQueued };
  struct Slot {
    SlotState state = SlotState::kFree;
    std::vector<std::uint8_t> bytes;  // sized once at construction
    std::size_t size = 0;
    Endpoint from;
    Clock::time_point release;
    std::uint64_t order = 0;
  };
  double uniform() noexcept;
  Slot* freeSlot() noexcept;
  Slot* nextDue(Clock::time_point now) noexcept;
  Clock::time_point earliestQueued() const noexcept;
  RecvResult deliver(Slot& slot, std::uint8_t* buffer, std::size_t capacity) noexcept;
  void releaseHeld(Clock::time_point now) noexcept;

  Transport& inner_;
  FaultConfig config_;
  FaultCounters counters_;
  std::mt19937_64 rng_;
  std::vector<Slot> slots_;
  std::uint64_t order_ = 0;
  std::vector<std::uint8_t> scratch_;
};

}  // namespace petmoco::net
