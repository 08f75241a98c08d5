// SPDX-License-Identifier: MIT
// In-process co-simulation: datagrams to frames for a board stepper.
#include "petmoco/cosim/core_transport.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <utility>

namespace petmoco::cosim {
namespace {
constexpr std::uint64_t kReplyStartCycles = 16;  // decision -> first reply byte (board.md 8)
}  // namespace

std::uint64_t wireCycles(std::size_t frame_bytes, double bits_per_s) noexcept {
  if (!(bits_per_s > 0.0)) return 0;
  const double bytes =
      8.0 + static_cast<double>(std::max<std::size_t>(frame_bytes, 60)) + 12.0 + 4.0;
  return static_cast<std::uint64_t>(std::ceil(bytes * 8.0 / bits_per_s * kSysclkHz));
}

CoreDatagramHandler::CoreDatagramHandler(BoardStepper& core, const LinkConfig& link,
                                         rt::SimulatedClock* host_clock)
    : core_(core), link_(link), host_clock_(host_clock) {}

void CoreDatagramHandler::handle(const std::uint8_t* request, std::size_t size,
                                 net::Destination dest, net::ReplyBuffer& reply) noexcept {
  reply.size = 0;
  ++counters_.requests;
  try {
    if (link_.idle_cycles_before_request > 0) core_.advance(link_.idle_cycles_before_request);
    const bool broadcast = dest == net::Destination::kBroadcast;
    const std::vector<std::uint8_t> data(request, request + size);
    const auto frame = simnet::padded(simnet::udpFrame(
        broadcast ? simnet::kBroadcastMac : simnet::boardMac(link_.board_id), link_.host_mac,
        link_.host_ip, broadcast ? link_.broadcast_ip : link_.board_ip, link_.host_port, 1394,
        data));
    if (link_.wire_bits_per_s > 0.0) core_.advance(wireCycles(frame.size(), link_.wire_bits_per_s));
    replies_.clear();
    const std::uint64_t decision = core_.cycle() + frame.size();
    if (!core_.exchange(frame, replies_)) ++counters_.wedged;
    bool answered = false;
    for (const auto& f : replies_) {
      const std::vector<std::uint8_t> payload = simnet::udpPayload(f.bytes);
      if (payload.empty()) {
        ++counters_.non_udp_frames;
        continue;
      }
      if (answered || payload.size() > reply.capacity) {
        ++counters_.extra_frames;
        continue;
      }
      std::memcpy(reply.data, payload.data(), payload.size());
      reply.size = payload.size();
      answered = true;
      ++counters_.replies;
      if (host_clock_ != nullptr) {
        // From the decision cycle by the timing rule of docs/board.md section 8 (the reply's first
        // byte 16 cycles later), not from this firmware's own reply cycle, so that both firmwares
        // give the host the same times (the RTL's reply starts a few cycles apart).
        const double arrival = static_cast<double>(
            decision + kReplyStartCycles + wireCycles(f.bytes.size(), link_.wire_bits_per_s));
        const auto ns = static_cast<std::int64_t>(std::llround(arrival * (1e9 / kSysclkHz)));
        host_clock_->setNs(std::max(host_clock_->nowNs(), ns));
      }
    }
  } catch (const std::exception&) {
    ++counters_.failures;
    reply.size = 0;
  }
}

}  // namespace petmoco::cosim
