// SPDX-License-Identifier: MIT
// In-process co-simulation: datagrams to frames for a simulated board core, and the model core.
#include "petmoco/cosim/core_transport.hpp"

#include <algorithm>
#include <cstring>
#include <exception>
#include <utility>

#include "petmoco/plant/string_encoder.hpp"

namespace petmoco::cosim {

Lines linesAt(const PositionSource& positions, std::uint64_t cycle, std::int64_t counts_per_rev) {
  Lines l;
  for (int ch = 1; ch <= kChannels; ++ch) {
    const std::int64_t p = positions ? positions(ch, cycle) : 0;
    const plant::QuadratureLevels q = plant::levelsAt(p, counts_per_rev);
    const auto bit = static_cast<std::uint8_t>(1u << (ch - 1));
    if (q.a) l.a = static_cast<std::uint8_t>(l.a | bit);
    if (q.b) l.b = static_cast<std::uint8_t>(l.b | bit);
    if (q.index) l.index = static_cast<std::uint8_t>(l.index | bit);
  }
  return l;
}

ModelCore::ModelCore(int board_id, PositionSource positions, std::int64_t counts_per_rev)
    : core_(board_id),
      bank_(kChannels),
      positions_(std::move(positions)),
      counts_per_rev_(counts_per_rev) {
  model::EncBankInputs in;
  in.rst = true;
  bank_.step(in);  // the reset edge; cycle 0 is the first cycle after it
  core_.reset(0);
}

void ModelCore::step(bool snap, const model::EncWrite* write) {
  const Lines l = linesAt(positions_, cycle_, counts_per_rev_);
  model::EncBankInputs in;
  in.a = l.a;
  in.b = l.b;
  in.index = l.index;
  in.snap = snap;
  if (write != nullptr) {
    in.reg_wen = true;
    in.reg_waddr = write->addr;
    in.reg_wdata = write->data;
  }
  bank_.step(in);
  sync_[1] = sync_[0];
  sync_[0] = l;
  ++cycle_;
}

void ModelCore::advance(std::uint64_t n) {
  for (std::uint64_t i = 0; i < n; ++i) step();
}

bool ModelCore::exchange(const std::vector<std::uint8_t>& frame,
                         std::vector<std::vector<std::uint8_t>>& replies) {
  if (frame.empty()) return true;
  const std::uint64_t first = cycle_;
  for (std::size_t i = 0; i < frame.size(); ++i) step();  // one byte per cycle
  model::CoreContext ctx;
  ctx.decision_cycle = cycle_;
  ctx.rx_time = static_cast<std::uint16_t>(std::min<std::size_t>(frame.size() - 1, 0xFFFF));
  ctx.enc = &bank_;
  ctx.digin = static_cast<std::uint32_t>(sync_[1].a) << 24 |
              static_cast<std::uint32_t>(sync_[1].b) << 16 |
              static_cast<std::uint32_t>(sync_[1].index) << 8;
  model::CoreResult res = core_.process(frame.data(), frame.size(), false, ctx);
  step(res.rt_snapshot, res.enc_writes.empty() ? nullptr : &res.enc_writes[0]);
  for (std::size_t k = 1; k < res.enc_writes.size(); ++k) step(false, &res.enc_writes[k]);
  if (res.replied) {
    const std::uint64_t start = ctx.decision_cycle + kTurnaround;
    while (cycle_ < start) step();
    if (res.reply_total_time_offset >= 0) {
      const auto total = static_cast<std::uint16_t>(std::min<std::uint64_t>(start - first, 0xFFFF));
      const auto at = static_cast<std::size_t>(res.reply_total_time_offset);
      res.reply[at] = static_cast<std::uint8_t>(total >> 8);
      res.reply[at + 1] = static_cast<std::uint8_t>(total);
    }
    advance(res.reply.size());
    replies.push_back(std::move(res.reply));
  }
  return true;
}

CoreDatagramHandler::CoreDatagramHandler(CoreBackend& core, const LinkConfig& link)
    : core_(core), link_(link) {}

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
    replies_.clear();
    if (!core_.exchange(frame, replies_)) ++counters_.wedged;
    bool answered = false;
    for (const auto& f : replies_) {
      const std::vector<std::uint8_t> payload = simnet::udpPayload(f);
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
    }
  } catch (const std::exception&) {
    ++counters_.failures;
    reply.size = 0;
  }
}

}  // namespace petmoco::cosim
