// SPDX-License-Identifier: MIT
// Length-field framing of the UR real-time stream with resynchronisation after garbage.
#include "petmoco/ur/framer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace petmoco::ur {

void RtFramer::reset() noexcept {
  head_ = tail_ = 0;
  detected_ = RtVersion::kUnknown;
  resyncing_ = false;
  has_time_ = false;
}

void RtFramer::compact() noexcept {
  if (head_ == 0) return;
  const std::size_t n = tail_ - head_;
  if (n > 0) std::memmove(buf_.data(), buf_.data() + head_, n);
  head_ = 0;
  tail_ = n;
}

std::size_t RtFramer::push(const std::uint8_t* data, std::size_t n) noexcept {
  const std::size_t room = writable();
  const std::size_t take = std::min(room, n);
  if (take > 0) std::memcpy(buf_.data() + tail_, data, take);
  tail_ += take;
  counters_.overflow_bytes += n - take;
  return take;
}

std::uint8_t* RtFramer::writePtr() noexcept {
  compact();
  return buf_.data() + tail_;
}

std::size_t RtFramer::writable() noexcept {
  compact();
  return kCapacity - tail_;
}

void RtFramer::commit(std::size_t n) noexcept { tail_ = std::min(kCapacity, tail_ + n); }

bool RtFramer::acceptableSize(std::uint32_t size) const noexcept {
  const RtVersion v = version();
  if (v != RtVersion::kUnknown) return size == rtPacketSize(v);
  return rtVersionFromSize(size) != RtVersion::kUnknown;
}

bool RtFramer::next(proto::ByteView& packet) noexcept {
  while (tail_ - head_ >= 4) {
    const std::uint8_t* p = buf_.data() + head_;
    const std::size_t avail = tail_ - head_;
    const std::uint32_t size = proto::loadBe32(p);
    bool candidate = acceptableSize(size);
    if (candidate) {
      // The time field must be plausible: finite, non-negative and, once a packet has been cut,
      // not far from the last one (a valid-looking length inside garbage rarely passes this).
      if (avail < 12) return false;
      const double t = loadBeDouble(p + 4);
      candidate = std::isfinite(t) && t >= 0.0 && t < 1.0e9;
      if (candidate && has_time_) candidate = t > last_time_ - 1.0 && t < last_time_ + 3600.0;
    }
    if (candidate && resyncing_) {
      // While resynchronising, also the bytes after it must start a packet (or be the end).
      if (avail < size) return false;
      if (avail != size) {
        if (avail < static_cast<std::size_t>(size) + 4) return false;
        candidate = acceptableSize(proto::loadBe32(p + size));
      }
    }
    if (!candidate) {
      if (!resyncing_) {
        resyncing_ = true;
        ++counters_.resyncs;
      }
      ++head_;
      ++counters_.garbage_bytes;
      continue;
    }
    if (avail < size) return false;
    packet.data = p;
    packet.size = size;
    head_ += size;
    resyncing_ = false;
    last_time_ = loadBeDouble(p + 4);
    has_time_ = true;
    if (detected_ == RtVersion::kUnknown) detected_ = rtVersionFromSize(size);
    ++counters_.packets;
    return true;
  }
  return false;
}

}  // namespace petmoco::ur
