// SPDX-License-Identifier: MIT
// The reference-model firmware as a BoardStepper (frame-level core, encoder bank with skipping).
#include "petmoco/cosim/model_board.hpp"

#include <algorithm>
#include <utility>

#include "petmoco/error.hpp"

namespace petmoco::cosim {
namespace {

int checkedId(int board_id) {
  if (board_id < 0 || board_id > 15) throw ConfigError("board id must be 0..15");
  return board_id;
}

}  // namespace

ModelBoard::ModelBoard(int board_id, plant::LineSource& lines, m25p16::Timing prom_timing,
                       InterfaceBoard board)
    : core_(checkedId(board_id), board),
      bank_(model::numChannels(board)),
      lines_(&lines),
      flash_(prom_timing) {
  model::EncBankInputs in;
  in.rst = true;
  bank_.step(in);  // the reset edge; cycle 0 is the first cycle after it
  core_.reset(0);
}

void ModelBoard::step(const plant::Lines& l, bool snap, const model::EncWrite* write) {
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
  if (promBusy()) {
    model::PromIfInputs p;
    p.miso = miso_;
    if (!prom_pending_.empty()) {
      p.we = true;
      p.waddr = prom_pending_.front().addr;
      p.wdata = prom_pending_.front().data;
      prom_pending_.pop_front();
    }
    const model::PromIfOutputs before = prom_.outputs();
    prom_.step(p);
    const model::PromIfOutputs o = prom_.outputs();
    if (o.cs_n != before.cs_n || o.sclk != before.sclk || o.mosi != before.mosi) {
      // Picoseconds at 49.152 MHz (20 345 ps per cycle), as cosim::RtlBoard.
      miso_ = flash_.step((cycle_ + 1) * 20345u, o.cs_n, o.sclk, o.mosi);
    }
  }
  sync_[1] = sync_[0];
  sync_[0] = model::diginOf(core_.interfaceBoard(), l.a, l.b, l.index, switches_);
  ++cycle_;
}

void ModelBoard::advanceTo(std::uint64_t target) {
  while (cycle_ < target) {
    const plant::Lines l = lines_->linesAt(cycle_);
    if (!skipping_ || promBusy()) {
      step(l);
      continue;
    }
    // The lines hold until `end`: the bank takes those edges channel by channel, each settled
    // channel in closed form (identical to stepping them, EncBank::stepConstant).
    const std::uint64_t end = std::min(target, std::max(lines_->holdUntil(cycle_), cycle_ + 1));
    const std::uint64_t n = end - cycle_;
    model::EncBankInputs in;
    in.a = l.a;
    in.b = l.b;
    in.index = l.index;
    bank_.stepConstant(n, in);
    const std::uint32_t raw = model::diginOf(core_.interfaceBoard(), l.a, l.b, l.index, switches_);
    sync_[1] = n >= 2 ? raw : sync_[0];
    sync_[0] = raw;
    cycle_ = end;
  }
}

bool ModelBoard::exchange(const std::uint8_t* frame, std::size_t len,
                          std::vector<CoreFrame>& replies) {
  if (len == 0) return true;
  const std::uint64_t first = cycle_;
  advanceTo(first + len);  // one byte per cycle
  const std::uint64_t decision = cycle_;
  model::CoreContext ctx;
  // The core model counts from its reset "write": the RTL's reset ends with the edge before the
  // first running cycle (tests/core: reset(3), first cycle 4), so the model's clock is one ahead
  // of this stepper's cycle numbering; then the timestamps and the watchdog agree with the RTL.
  ctx.decision_cycle = decision + 1;
  ctx.rx_time = static_cast<std::uint16_t>(std::min<std::size_t>(len - 1, 0xFFFF));
  ctx.enc = &bank_;
  ctx.prom = &prom_;
  // DIGIN: the raw lines (and the QLA's switches) through the two-flop synchronizer.
  ctx.digin = sync_[1];
  model::CoreResult res = core_.process(frame, len, false, ctx);
  for (const auto& w : res.prom_writes) prom_pending_.push_back(w);
  // The decision edge: snapshot strobe and the channel writes (one edge each).
  step(lines_->linesAt(cycle_), res.rt_snapshot,
       res.enc_writes.empty() ? nullptr : &res.enc_writes[0]);
  for (std::size_t k = 1; k < res.enc_writes.size(); ++k) {
    step(lines_->linesAt(cycle_), false, &res.enc_writes[k]);
  }
  if (res.replied) {
    const std::uint64_t start = decision + kTurnaround;
    advanceTo(start);
    if (res.reply_total_time_offset >= 0) {
      const auto total = static_cast<std::uint16_t>(std::min<std::uint64_t>(start - first, 0xFFFF));
      const auto at = static_cast<std::size_t>(res.reply_total_time_offset);
      res.reply[at] = static_cast<std::uint8_t>(total >> 8);
      res.reply[at + 1] = static_cast<std::uint8_t>(total);
    }
    advanceTo(cycle_ + res.reply.size());
    replies.push_back({std::move(res.reply), start});
  }
  return true;
}

}  // namespace petmoco::cosim
