// SPDX-License-Identifier: MIT
// In-process transport: a simulated board answers synchronously inside send().
#include <cstring>

#include "petmoco/net/transport.hpp"

namespace petmoco::net {

bool InProcessTransport::send(const std::uint8_t* data, std::size_t size,
                              Destination dest) noexcept {
  ReplyBuffer reply{scratch_.data(), scratch_.size(), 0};
  handler_.handle(data, size, dest, reply);
  if (reply.size > 0) {
    if (!inject(scratch_.data(), reply.size)) ++overflows_;
  }
  return true;
}

bool InProcessTransport::inject(const std::uint8_t* data, std::size_t size) noexcept {
  if (count_ == kQueueDepth || size > proto::kMaxDatagramSize) return false;
  Slot& slot = queue_[(head_ + count_) % kQueueDepth];
  std::memcpy(slot.bytes.data(), data, size);
  slot.size = size;
  ++count_;
  return true;
}

RecvResult InProcessTransport::receive(std::uint8_t* buffer, std::size_t capacity,
                                       std::chrono::nanoseconds) noexcept {
  RecvResult r;
  if (count_ == 0) return r;  // nothing can arrive before the next send
  const Slot& slot = queue_[head_];
  head_ = (head_ + 1) % kQueueDepth;
  --count_;
  r.status = RecvStatus::kOk;
  r.size = slot.size;
  r.truncated = slot.size > capacity;
  std::memcpy(buffer, slot.bytes.data(), r.truncated ? capacity : slot.size);
  return r;
}

}  // namespace petmoco::net
