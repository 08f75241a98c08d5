// SPDX-License-Identifier: MIT
// Fault-injecting transport wrapper (seeded, per-datagram rates, exact counters).
#include "petmoco/net/fault_injection.hpp"

#include <algorithm>
#include <cstring>
#include <string>
#include <thread>

#include "petmoco/error.hpp"

namespace petmoco::net {

namespace {
void checkRate(double rate, const char* name) {
  if (!(rate >= 0.0 && rate <= 1.0)) {
    throw ConfigError(std::string("FaultConfig: ") + name + " must be in [0, 1], is " +
                      std::to_string(rate));
  }
}
}  // namespace

FaultInjectingTransport::FaultInjectingTransport(Transport& inner, const FaultConfig& config)
    : inner_(inner), config_(config), rng_(config.seed), slots_(kSlots) {
  checkRate(config.drop_request, "drop_request");
  checkRate(config.drop_reply, "drop_reply");
  checkRate(config.duplicate_reply, "duplicate_reply");
  checkRate(config.reorder_reply, "reorder_reply");
  checkRate(config.delay_reply, "delay_reply");
  checkRate(config.corrupt_reply, "corrupt_reply");
  const double sum = config.drop_reply + config.duplicate_reply + config.reorder_reply +
                     config.delay_reply + config.corrupt_reply;
  if (sum > 1.0 + 1e-12) {
    throw ConfigError("FaultConfig: reply fault rates sum to " + std::to_string(sum) + " > 1");
  }
  for (Slot& s : slots_) s.bytes.resize(proto::kMaxDatagramSize);
  scratch_.resize(proto::kMaxDatagramSize);
}

double FaultInjectingTransport::uniform() noexcept {
  // 53 random bits -> [0, 1).
  return static_cast<double>(rng_() >> 11) * (1.0 / 9007199254740992.0);
}

bool FaultInjectingTransport::send(const std::uint8_t* data, std::size_t size,
                                   Destination dest) noexcept {
  ++counters_.requests;
  if (config_.drop_request > 0.0 && uniform() < config_.drop_request) {
    ++counters_.requests_dropped;
    return true;  // lost on the wire: the sender cannot tell
  }
  return inner_.send(data, size, dest);
}

std::size_t FaultInjectingTransport::inFlight() const noexcept {
  return static_cast<std::size_t>(std::count_if(
      slots_.begin(), slots_.end(), [](const Slot& s) { return s.state != SlotState::kFree; }));
}

FaultInjectingTransport::Slot* FaultInjectingTransport::freeSlot() noexcept {
  for (Slot& s : slots_) {
    if (s.state == SlotState::kFree) return &s;
  }
  return nullptr;
}

FaultInjectingTransport::Slot* FaultInjectingTransport::nextDue(Clock::time_point now) noexcept {
  Slot* best = nullptr;
  for (Slot& s : slots_) {
    if (s.state != SlotState::kQueued || s.release > now) continue;
    if (best == nullptr || s.release < best->release ||
        (s.release == best->release && s.order < best->order)) {
      best = &s;
    }
  }
  return best;
}

Clock::time_point FaultInjectingTransport::earliestQueued() const noexcept {
  Clock::time_point t = Clock::time_point::max();
  for (const Slot& s : slots_) {
    if (s.state == SlotState::kQueued) t = std::min(t, s.release);
  }
  return t;
}

RecvResult FaultInjectingTransport::deliver(Slot& slot, std::uint8_t* buffer,
                                            std::size_t capacity) noexcept {
  RecvResult r;
  r.status = RecvStatus::kOk;
  r.size = slot.size;
  r.truncated = slot.size > capacity;
  r.from = slot.from;
  std::memcpy(buffer, slot.bytes.data(), std::min(slot.size, capacity));
  slot.state = SlotState::kFree;
  return r;
}

void FaultInjectingTransport::releaseHeld(Clock::time_point now) noexcept {
  for (Slot& s : slots_) {
    if (s.state == SlotState::kHeld) {
      s.state = SlotState::kQueued;
      s.release = now;
      s.order = order_++;
      ++counters_.reordered;
    }
  }
}

RecvResult FaultInjectingTransport::receive(std::uint8_t* buffer, std::size_t capacity,
                                            std::chrono::nanoseconds timeout) noexcept {
  const Clock::time_point deadline = Clock::now() + timeout;
  for (;;) {
    Clock::time_point now = Clock::now();
    if (Slot* due = nextDue(now)) return deliver(*due, buffer, capacity);
    const Clock::time_point wake = std::min(deadline, earliestQueued());
    const auto wait = std::max(Clock::duration::zero(), wake - now);
    RecvResult r = inner_.receive(scratch_.data(), scratch_.size(),
                                  std::chrono::duration_cast<std::chrono::nanoseconds>(wait));
    now = Clock::now();
    if (r.status == RecvStatus::kError) return r;
    if (r.status == RecvStatus::kTimeout) {
      const Clock::time_point next = earliestQueued();
      if (next <= now) continue;
      if (next < deadline) {
        // The inner transport returned early (in-process: nothing more can come); sleep until
        // the delayed reply is due.
        std::this_thread::sleep_until(next);
        continue;
      }
      if (now >= deadline || next == Clock::time_point::max()) return r;
      std::this_thread::sleep_until(deadline);
      return r;
    }
    ++counters_.replies;
    const std::size_t size = std::min(r.size, scratch_.size());
    const double u = uniform();
    double edge = config_.drop_reply;
    if (u < edge) {
      ++counters_.replies_dropped;
      continue;
    }
    edge += config_.duplicate_reply;
    if (u < edge) {
      if (Slot* s = freeSlot()) {
        std::memcpy(s->bytes.data(), scratch_.data(), size);
        s->size = size;
        s->from = r.from;
        s->state = SlotState::kQueued;
        s->release = now;
        s->order = order_++;
        ++counters_.duplicated;
      }
    } else if (u < (edge += config_.reorder_reply)) {
      const bool already_held = std::any_of(
          slots_.begin(), slots_.end(), [](const Slot& s) { return s.state == SlotState::kHeld; });
      Slot* s = already_held ? nullptr : freeSlot();
      if (s != nullptr) {
        std::memcpy(s->bytes.data(), scratch_.data(), size);
        s->size = size;
        s->from = r.from;
        s->state = SlotState::kHeld;
        continue;
      }
    } else if (u < (edge += config_.delay_reply)) {
      if (Slot* s = freeSlot()) {
        std::memcpy(s->bytes.data(), scratch_.data(), size);
        s->size = size;
        s->from = r.from;
        s->state = SlotState::kQueued;
        s->release = now + config_.delay;
        s->order = order_++;
        ++counters_.delayed;
        continue;
      }
    } else if (u < (edge += config_.corrupt_reply)) {
      // Flip one bit of the 1394 packet (everything before the 8 extra-data bytes).
      const std::size_t span = size > proto::kExtraDataSize ? size - proto::kExtraDataSize : size;
      if (span > 0) {
        const std::size_t byte = static_cast<std::size_t>(rng_() % span);
        scratch_[byte] = static_cast<std::uint8_t>(scratch_[byte] ^ (1u << (rng_() % 8)));
        ++counters_.corrupted;
      }
    }
    // Deliver this reply now; a held (reordered) reply follows it.
    releaseHeld(now);
    RecvResult out;
    out.status = RecvStatus::kOk;
    out.size = r.size;
    out.truncated = r.size > capacity;
    out.from = r.from;
    std::memcpy(buffer, scratch_.data(), std::min(size, capacity));
    return out;
  }
}

}  // namespace petmoco::net
