// SPDX-License-Identifier: MIT
// Register access to a board over any Transport: transaction labels, stale-reply flush, timeouts,
// bus-generation tracking and counters. No allocation, lock or exception on any read or write.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>

#include "petmoco/net/transport.hpp"
#include "petmoco/proto/packet.hpp"

namespace petmoco::net {

struct ClientConfig {
  /// Per-request reply timeout (1 ms for real-time reads; the stock dVRK host uses 20 ms).
  std::chrono::microseconds timeout{1000};
  /// Reply CRCs: Rev 7 boards send 0, so the default accepts zero and checks anything else.
  proto::CrcPolicy crc_policy = proto::CrcPolicy::kCheckNonZero;
  /// Adopt the board's bus generation (from the extra data) for later requests, as the stock host
  /// does after its automatic rescan. If false, generationMismatch() stays set until the caller
  /// calls setBusGeneration().
  bool auto_adopt_generation = true;
  /// A label whose request timed out is not reused for this long, so that its late reply can never
  /// be taken for the answer to a newer request with the same label. If all 64 labels are
  /// quarantined (heavy loss), the one that timed out longest ago is reused.
  std::chrono::milliseconds tl_quarantine{100};
  std::uint8_t fw_flags = 0;  ///< FwCtrl byte 0 of every request (proto::kFwCtrlNoForward)
};

/// Every received datagram is counted in exactly one of answered, malformed, late, duplicate,
/// mismatched and dropped_by_board.
struct ClientCounters {
  std::uint64_t sent = 0;  ///< requests handed to the transport (reads and writes)
  std::uint64_t send_failed = 0;
  std::uint64_t answered = 0;            ///< replies accepted as the answer to the current read
  std::uint64_t timed_out = 0;           ///< reads with no valid answer before their deadline
  std::uint64_t malformed = 0;           ///< undecodable, truncated or bad-CRC datagrams
  std::uint64_t late = 0;                ///< valid replies to an earlier read that had timed out
  std::uint64_t duplicate = 0;           ///< valid replies to a read already answered
  std::uint64_t mismatched = 0;          ///< valid replies that answer nothing outstanding
  std::uint64_t dropped_by_board = 0;    ///< extra-data-only replies (bus reset / generation)
  std::uint64_t flushed = 0;             ///< datagrams found queued before a request was sent
  std::uint64_t generation_changes = 0;  ///< changes of the board's bus generation seen
  std::uint64_t receive_errors = 0;
};

enum class Status : std::uint8_t {
  kOk,
  kTimeout,         ///< no valid reply in time
  kDroppedByBoard,  ///< the board answered with extra data only
  kSendFailed,
  kReceiveFailed,
  kBadArgument,  ///< node/size out of range
};
const char* statusName(Status status) noexcept;

class Client {
 public:
  explicit Client(Transport& transport, const ClientConfig& config = {}) noexcept;

  Status readQuadlet(std::uint8_t node, std::uint64_t address, std::uint32_t& value,
                     Destination dest = Destination::kUnicast) noexcept;
  Status writeQuadlet(std::uint8_t node, std::uint64_t address, std::uint32_t value,
                      Destination dest = Destination::kUnicast) noexcept;
  /// Reads `nquads` quadlets into host-order `quadlets`.
  Status readBlock(std::uint8_t node, std::uint64_t address, std::uint32_t* quadlets,
                   std::size_t nquads, Destination dest = Destination::kUnicast) noexcept;
  /// Zero-copy block read: on kOk `data` points at `nbytes` big-endian bytes inside the client's
  /// receive buffer, valid until the next call on this client.
  Status readBlockRaw(std::uint8_t node, std::uint64_t address, std::size_t nbytes,
                      const std::uint8_t*& data, Destination dest = Destination::kUnicast) noexcept;
  Status writeBlock(std::uint8_t node, std::uint64_t address, const std::uint32_t* quadlets,
                    std::size_t nquads, Destination dest = Destination::kUnicast) noexcept;

  /// Classifies and discards whatever is queued now; returns how many datagrams there were.
  std::size_t flush() noexcept;

  const ClientCounters& counters() const noexcept { return counters_; }
  void resetCounters() noexcept { counters_ = ClientCounters{}; }
  /// Extra data of the last reply that carried it.
  const proto::ExtraData& lastExtraData() const noexcept { return last_extra_; }
  /// Generation the client sends in FwCtrl byte 1.
  std::uint8_t busGeneration() const noexcept { return host_generation_; }
  void setBusGeneration(std::uint8_t generation) noexcept { host_generation_ = generation; }
  /// The board's generation as last seen in extra data.
  std::uint8_t boardBusGeneration() const noexcept { return board_generation_; }
  bool generationMismatch() const noexcept { return board_generation_ != host_generation_; }
  std::uint8_t lastTl() const noexcept { return tl_; }
  void setTimeout(std::chrono::microseconds timeout) noexcept { config_.timeout = timeout; }
  const ClientConfig& config() const noexcept { return config_; }

 private:
  enum class TlState : std::uint8_t { kUnused, kPending, kAnswered, kTimedOut, kWrite };
  enum class Outcome : std::uint8_t { kAnswer, kDroppedByBoard, kOther };

  std::uint8_t nextTl(Clock::time_point now) noexcept;
  proto::RequestHeader header(std::uint8_t node, std::uint64_t address) noexcept;
  bool sendRequest(std::size_t size, Destination dest) noexcept;
  Status awaitReply(const proto::ReplyExpectation& expected, proto::Reply& reply) noexcept;
  Outcome classify(const RecvResult& r, const proto::ReplyExpectation* current,
                   proto::Reply& reply) noexcept;
  void noteExtra(const proto::ExtraData& extra) noexcept;

  Transport& transport_;
  ClientConfig config_;
  ClientCounters counters_;
  std::uint8_t tl_ = 0;
  std::uint8_t host_generation_ = 0;
  std::uint8_t board_generation_ = 0;
  proto::ExtraData last_extra_;
  std::array<TlState, 64> tl_state_{};
  std::array<Clock::time_point, 64> tl_timed_out_at_{};
  std::array<std::uint8_t, proto::kMaxDatagramSize> tx_{};
  std::array<std::uint8_t, proto::kMaxDatagramSize + 64> rx_{};
};

}  // namespace petmoco::net
