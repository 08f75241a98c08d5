// SPDX-License-Identifier: MIT
// RtStream: framing, decode and missed-cycle accounting shared by every RobotConnection.
#include "petmoco/ur/connection.hpp"

#include <cmath>

namespace petmoco::ur {

double RtStream::period() const noexcept {
  if (period_s_ > 0.0) return period_s_;
  return nominalPeriod(framer_.version());
}

void RtStream::reset() noexcept {
  framer_.reset();
  has_time_ = false;
}

std::size_t RtStream::feed(const std::uint8_t* data, std::size_t n,
                           ConnectionStats& stats) noexcept {
  std::size_t decoded = 0;
  while (n > 0) {
    const std::size_t took = framer_.push(data, n);
    data += took;
    n -= took;
    stats.bytes_received += took;
    decoded += drain(stats);
    if (took == 0) break;  // cannot happen after a drain; guard against a stuck loop
  }
  return decoded;
}

std::size_t RtStream::drain(ConnectionStats& stats) noexcept {
  std::size_t decoded = 0;
  proto::ByteView packet;
  while (framer_.next(packet)) {
    if (decodeRtPacket(packet.data, packet.size, scratch_, expected_) != DecodeStatus::kOk) {
      ++stats.decode_errors;
      continue;
    }
    const double t = scratch_.time_s;
    if (has_time_ && std::isfinite(t)) {
      const double steps = (t - last_time_) / period();
      if (steps < 0.5) {
        ++stats.time_regressions;
      } else {
        const double k = std::round(steps);
        if (k > 1.0 && k < 1.0e9) stats.missed_cycles += static_cast<std::uint64_t>(k) - 1;
      }
    }
    if (std::isfinite(t)) {
      last_time_ = t;
      has_time_ = true;
    }
    latest_ = scratch_;
    has_state_ = true;
    ++stats.packets;
    ++decoded;
  }
  const FramerCounters& fc = framer_.counters();
  stats.resyncs += fc.resyncs - last_resyncs_;
  stats.garbage_bytes += fc.garbage_bytes - last_garbage_;
  last_resyncs_ = fc.resyncs;
  last_garbage_ = fc.garbage_bytes;
  return decoded;
}

}  // namespace petmoco::ur
