// SPDX-License-Identifier: MIT
// Board register access over a Transport (labels, flush, timeouts, generation, counters).
#include "petmoco/net/client.hpp"

#include <cstring>

namespace petmoco::net {

using proto::CodecError;

const char* statusName(Status status) noexcept {
  switch (status) {
    case Status::kOk:
      return "ok";
    case Status::kTimeout:
      return "timeout";
    case Status::kDroppedByBoard:
      return "dropped by board (extra data only)";
    case Status::kSendFailed:
      return "send failed";
    case Status::kReceiveFailed:
      return "receive failed";
    case Status::kBadArgument:
      return "bad argument";
  }
  return "unknown status";
}

Client::Client(Transport& transport, const ClientConfig& config) noexcept
    : transport_(transport), config_(config) {}

std::uint8_t Client::nextTl(Clock::time_point now) noexcept {
  // Skip labels whose request timed out recently: their late reply may still be on its way.
  // If every label is quarantined, take the one that timed out longest ago.
  std::uint8_t oldest = static_cast<std::uint8_t>((tl_ + 1) & proto::kMaxTl);
  for (unsigned i = 1; i <= 64; ++i) {
    const auto candidate = static_cast<std::uint8_t>((tl_ + i) & proto::kMaxTl);
    if (tl_state_[candidate] != TlState::kTimedOut ||
        now - tl_timed_out_at_[candidate] >= config_.tl_quarantine) {
      tl_ = candidate;
      return tl_;
    }
    if (tl_timed_out_at_[candidate] < tl_timed_out_at_[oldest]) oldest = candidate;
  }
  tl_ = oldest;
  return tl_;
}

proto::RequestHeader Client::header(std::uint8_t node, std::uint64_t address) noexcept {
  proto::RequestHeader h;
  h.fw_flags = config_.fw_flags;
  h.bus_generation = host_generation_;
  h.node = node;
  h.tl = nextTl(Clock::now());
  h.address = address;
  return h;
}

bool Client::sendRequest(std::size_t size, Destination dest) noexcept {
  if (!transport_.send(tx_.data(), size, dest)) {
    ++counters_.send_failed;
    return false;
  }
  ++counters_.sent;
  return true;
}

void Client::noteExtra(const proto::ExtraData& extra) noexcept {
  last_extra_ = extra;
  if (extra.bus_generation != board_generation_) {
    ++counters_.generation_changes;
    board_generation_ = extra.bus_generation;
  }
  if (config_.auto_adopt_generation) host_generation_ = board_generation_;
}

Client::Outcome Client::classify(const RecvResult& r, const proto::ReplyExpectation* current,
                                 proto::Reply& reply) noexcept {
  if (r.truncated || proto::decodeReply(rx_.data(), r.size, reply) != CodecError::kOk ||
      proto::checkReplyCrc(reply, config_.crc_policy) != CodecError::kOk) {
    ++counters_.malformed;
    return Outcome::kOther;
  }
  noteExtra(reply.extra);
  if (reply.kind == proto::ReplyKind::kExtraOnly) {
    ++counters_.dropped_by_board;
    return current != nullptr ? Outcome::kDroppedByBoard : Outcome::kOther;
  }
  const std::uint8_t tl = reply.header.tl;
  if (current != nullptr && tl == current->tl) {
    if (proto::matchReply(reply, *current) == CodecError::kOk) {
      ++counters_.answered;
      tl_state_[tl] = TlState::kAnswered;
      return Outcome::kAnswer;
    }
    ++counters_.mismatched;
    return Outcome::kOther;
  }
  switch (tl_state_[tl]) {
    case TlState::kTimedOut:
      ++counters_.late;
      tl_state_[tl] = TlState::kAnswered;
      break;
    case TlState::kAnswered:
      ++counters_.duplicate;
      break;
    default:
      ++counters_.mismatched;
      break;
  }
  return Outcome::kOther;
}

std::size_t Client::flush() noexcept {
  std::size_t n = 0;
  proto::Reply reply;
  for (;;) {
    const RecvResult r = transport_.receive(rx_.data(), rx_.size(), std::chrono::nanoseconds(0));
    if (r.status != RecvStatus::kOk) {
      if (r.status == RecvStatus::kError) ++counters_.receive_errors;
      break;
    }
    ++n;
    ++counters_.flushed;
    classify(r, nullptr, reply);
  }
  return n;
}

Status Client::awaitReply(const proto::ReplyExpectation& expected, proto::Reply& reply) noexcept {
  const Clock::time_point deadline = Clock::now() + config_.timeout;
  for (;;) {
    const auto remaining = deadline - Clock::now();
    const auto wait = remaining > Clock::duration::zero()
                          ? std::chrono::duration_cast<std::chrono::nanoseconds>(remaining)
                          : std::chrono::nanoseconds(0);
    const RecvResult r = transport_.receive(rx_.data(), rx_.size(), wait);
    if (r.status == RecvStatus::kError) {
      ++counters_.receive_errors;
      tl_state_[expected.tl] = TlState::kTimedOut;
      tl_timed_out_at_[expected.tl] = Clock::now();
      return Status::kReceiveFailed;
    }
    if (r.status == RecvStatus::kTimeout) break;
    const Outcome o = classify(r, &expected, reply);
    if (o == Outcome::kAnswer) return Status::kOk;
    if (o == Outcome::kDroppedByBoard) {
      tl_state_[expected.tl] = TlState::kTimedOut;  // a reply could still follow
      tl_timed_out_at_[expected.tl] = Clock::now();
      return Status::kDroppedByBoard;
    }
    if (Clock::now() >= deadline) break;
  }
  ++counters_.timed_out;
  tl_state_[expected.tl] = TlState::kTimedOut;
  tl_timed_out_at_[expected.tl] = Clock::now();
  return Status::kTimeout;
}

Status Client::readQuadlet(std::uint8_t node, std::uint64_t address, std::uint32_t& value,
                           Destination dest) noexcept {
  if (node > proto::kBroadcastNode) return Status::kBadArgument;
  flush();
  const proto::RequestHeader h = header(node, address);
  const proto::EncodeResult e = proto::encodeQuadRead(tx_.data(), tx_.size(), h);
  if (!e) return Status::kBadArgument;
  tl_state_[h.tl] = TlState::kPending;
  if (!sendRequest(e.size, dest)) return Status::kSendFailed;
  proto::Reply reply;
  const Status s = awaitReply({h.tl, node, false, 0}, reply);
  if (s == Status::kOk) value = reply.quadlet;
  return s;
}

Status Client::writeQuadlet(std::uint8_t node, std::uint64_t address, std::uint32_t value,
                            Destination dest) noexcept {
  if (node > proto::kBroadcastNode) return Status::kBadArgument;
  const proto::RequestHeader h = header(node, address);
  const proto::EncodeResult e = proto::encodeQuadWrite(tx_.data(), tx_.size(), h, value);
  if (!e) return Status::kBadArgument;
  tl_state_[h.tl] = TlState::kWrite;
  return sendRequest(e.size, dest) ? Status::kOk : Status::kSendFailed;
}

Status Client::readBlockRaw(std::uint8_t node, std::uint64_t address, std::size_t nbytes,
                            const std::uint8_t*& data, Destination dest) noexcept {
  if (node > proto::kBroadcastNode || nbytes == 0 || nbytes % 4 != 0 ||
      nbytes > proto::kMaxBlockBytes) {
    return Status::kBadArgument;
  }
  flush();
  const proto::RequestHeader h = header(node, address);
  const proto::EncodeResult e = proto::encodeBlockRead(tx_.data(), tx_.size(), h, nbytes);
  if (!e) return Status::kBadArgument;
  tl_state_[h.tl] = TlState::kPending;
  if (!sendRequest(e.size, dest)) return Status::kSendFailed;
  proto::Reply reply;
  const Status s = awaitReply({h.tl, node, true, static_cast<std::uint16_t>(nbytes)}, reply);
  if (s == Status::kOk) data = reply.data;
  return s;
}

Status Client::readBlock(std::uint8_t node, std::uint64_t address, std::uint32_t* quadlets,
                         std::size_t nquads, Destination dest) noexcept {
  if (quadlets == nullptr || nquads > proto::kMaxBlockBytes / 4) return Status::kBadArgument;
  const std::uint8_t* data = nullptr;
  const Status s = readBlockRaw(node, address, 4 * nquads, data, dest);
  if (s == Status::kOk) {
    for (std::size_t i = 0; i < nquads; ++i) quadlets[i] = proto::loadBe32(data + 4 * i);
  }
  return s;
}

Status Client::writeBlock(std::uint8_t node, std::uint64_t address, const std::uint32_t* quadlets,
                          std::size_t nquads, Destination dest) noexcept {
  if (node > proto::kBroadcastNode || quadlets == nullptr) return Status::kBadArgument;
  const proto::RequestHeader h = header(node, address);
  const proto::EncodeResult e =
      proto::encodeBlockWriteQuadlets(tx_.data(), tx_.size(), h, quadlets, nquads);
  if (!e) return Status::kBadArgument;
  tl_state_[h.tl] = TlState::kWrite;
  return sendRequest(e.size, dest) ? Status::kOk : Status::kSendFailed;
}

}  // namespace petmoco::net
