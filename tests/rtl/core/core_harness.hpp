// SPDX-License-Identifier: MIT
// The board core RTL and its frame-level reference model side by side: every frame goes into
// both; the encoder-bank model runs in lock-step with the RTL, cycle by cycle, so that the model
// sees the bank in the decision cycle's state (docs/board.md section 8). Either build of the core:
// CoreHarness (8 channels) or QlaCoreHarness (the QLA build: 4 channels, "QLA1", the switches).
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <deque>
#include <string>
#include <utility>
#include <vector>

#include "petmoco/model/board_core.hpp"
#include "petmoco/model/enc_bank.hpp"
#include "petmoco/model/interface_board.hpp"
#include "petmoco/model/prom_if.hpp"
#include "petmoco/rtl/board_core_qla_sim.hpp"
#include "petmoco/rtl/board_core_sim.hpp"

namespace petmoco::test {

template <class Sim, model::InterfaceBoard kBoard>
class BasicCoreHarness {
 public:
  /// `a`, `b`, `index`: encoder line levels (bit k = channel k+1), held until setLines.
  BasicCoreHarness(std::uint32_t seed, int board_id, std::uint32_t a = 0, std::uint32_t b = 0,
                   std::uint32_t index = 0)
      : rtl_(seed, board_id), enc_(model::numChannels(kBoard)), core_(board_id, kBoard) {
    setLines(a, b, index);
    // BoardCoreSim held reset for edges 0..3; the models start in their reset state, which is
    // the state after edge 3, and the core model's reset "write" is at cycle 3.
    core_.reset(3);
  }

  /// New line levels (and QLA switch levels, model::kSwitchMask) for both, from the next tick on.
  void setLines(std::uint32_t a, std::uint32_t b, std::uint32_t index, std::uint16_t sw = 0) {
    a_ = a & 0xFFu;
    b_ = b & 0xFFu;
    i_ = index & 0xFFu;
    sw_ = static_cast<std::uint16_t>(sw & model::kSwitchMask);
    rtl_.top().enc_a_i = static_cast<CData>(a_);
    rtl_.top().enc_b_i = static_cast<CData>(b_);
    rtl_.top().enc_i_i = static_cast<CData>(i_);
    rtl_.top().sw_i = static_cast<SData>(sw_);
  }

  Sim& rtl() { return rtl_; }
  model::BoardCore& core() { return core_; }
  model::EncBank& enc() { return enc_; }
  /// Both PROM interfaces idle, with no write for the model's pending.
  bool promIdle() { return prom_pending_.empty() && prom_.idle() && rtl_.top().prom_cs_n_o != 0; }

  /// Stream behaviour of the RTL side (idle beats in, back-pressure out).
  void setGaps(double p) { rtl_.setGaps(p); }
  void setBackPressure(double p) { rtl_.setBackPressure(p); }

  void send(const std::vector<std::uint8_t>& frame, bool bad = false) {
    rtl_.send(frame, bad);
    frames_.push_back({frame, bad});
  }

  /// One cycle of both.
  void tick() {
    const std::uint64_t c = rtl_.cycle();
    rtl_.tick();
    model::EncBankInputs in;
    in.a = a_;
    in.b = b_;
    in.index = i_;
    if (!pending_.empty()) {
      in.reg_wen = true;
      in.reg_waddr = pending_.front().addr;
      in.reg_wdata = pending_.front().data;
      pending_.pop_front();
    }
    enc_.step(in);
    // DIGIN's two-flop synchronizer: during the next cycle it shows the raw value of this one's
    // predecessor (board_regs).
    digin_prev_ = digin_last_;
    digin_last_ = model::diginOf(kBoard, a_, b_, i_, sw_);
    // The PROM interface in lock-step too (MISO as the RTL's: not driven, 0), its writes one edge
    // each from the decision edge.
    model::PromIfInputs pin;
    pin.miso = rtl_.top().prom_miso_i != 0;
    if (!prom_pending_.empty()) {
      pin.we = true;
      pin.waddr = prom_pending_.front().addr;
      pin.wdata = prom_pending_.front().data;
      prom_pending_.pop_front();
    }
    prom_.step(pin);
    ++steps_;
    (void)c;
    // A frame whose last byte the edge just took is decided now, in the next cycle.
    auto& taken = rtl_.taken();
    while (processed_ < taken.size() && taken[processed_].last_beat != 0) {
      const auto& t = taken[processed_];
      model::CoreContext ctx;
      ctx.decision_cycle = t.last_beat + 1;
      const std::uint64_t rx = t.last_beat - t.first_beat;
      ctx.rx_time = static_cast<std::uint16_t>(rx > 0xFFFF ? 0xFFFF : rx);
      ctx.enc = &enc_;
      ctx.prom = &prom_;
      // The decision cycle t.last_beat + 1 shows the raw DIGIN of cycle t.last_beat - 1.
      ctx.digin = digin_prev_;
      const Frame f = frames_.front();
      frames_.pop_front();
      auto res = core_.process(f.bytes.data(), f.bytes.size(), f.bad, ctx);
      for (const auto& w : res.enc_writes) pending_.push_back(w);
      for (const auto& w : res.prom_writes) prom_pending_.push_back(w);
      if (res.replied) {
        expected_.push_back({res.reply, res.reply_total_time_offset, t.first_beat, ctx.rx_time,
                             freeRunningBytes(f.bytes, res.reply)});
      }
      last_drop_ = res.drop;
      ++processed_;
    }
  }

  /// Run until both are idle; then compare every reply so far. Returns false on a mismatch
  /// (with a message added to the test).
  bool settleAndCompare(const char* what, std::uint64_t max_cycles = 400000) {
    for (std::uint64_t n = 0; n < max_cycles; ++n) {
      tick();
      if (n >= 2 && rtl_.idle() && pending_.empty() && prom_pending_.empty() && prom_.idle() &&
          rtl_.top().prom_cs_n_o != 0)
        break;
    }
    if (!rtl_.idle()) {
      ADD_FAILURE() << what << ": the RTL core did not become idle";
      return false;
    }
    return compareReplies(what);
  }

  /// Replies the RTL sent against the model's, in order. Extra-data bytes 6-7 (total time) are
  /// checked for plausibility, not equality; `run_mask` lists reply byte ranges to ignore.
  bool compareReplies(const char* what,
                      const std::vector<std::pair<std::size_t, std::size_t>>& run_mask = {}) {
    auto& got = rtl_.replies();
    bool ok = true;
    while (!got.empty() || !expected_.empty()) {
      if (got.empty()) {
        ADD_FAILURE() << what << ": the model replied, the RTL did not ("
                      << expected_.front().bytes.size() << " bytes)";
        expected_.pop_front();
        ok = false;
        continue;
      }
      if (expected_.empty()) {
        ADD_FAILURE() << what << ": the RTL replied (" << got.front().bytes.size()
                      << " bytes), the model did not";
        got.pop_front();
        ok = false;
        continue;
      }
      auto r = got.front().bytes;
      auto e = expected_.front();
      const std::uint64_t first_out = got.front().first_beat;
      got.pop_front();
      expected_.pop_front();
      if (e.total_off >= 0 && static_cast<std::size_t>(e.total_off) + 2 <= r.size()) {
        const auto at = static_cast<std::size_t>(e.total_off);
        const unsigned total = static_cast<unsigned>(r[at] << 8 | r[at + 1]);
        const std::uint64_t bound = first_out - e.first_beat;
        if (!(total > e.rx_time && total < bound)) {
          std::string hexdump;
          for (std::size_t k = r.size() > 40 ? r.size() - 40 : 0; k < r.size(); ++k) {
            char buf[4];
            std::snprintf(buf, sizeof buf, "%02x", r[k]);
            hexdump += buf;
          }
          ADD_FAILURE() << what << ": total time " << total << " not in (" << e.rx_time << ", "
                        << bound << ") at reply byte " << at << "; reply " << hexdump;
          ok = false;
        }
        r[at] = r[at + 1] = 0;
      }
      for (const auto& m : e.mask) {
        for (std::size_t k = m.first; k < m.second && k < r.size() && k < e.bytes.size(); ++k)
          r[k] = e.bytes[k];
      }
      for (const auto& m : run_mask) {
        for (std::size_t k = m.first; k < m.second && k < r.size() && k < e.bytes.size(); ++k)
          r[k] = e.bytes[k];
      }
      if (r != e.bytes) {
        std::string diff;
        for (std::size_t k = 0; k < std::max(r.size(), e.bytes.size()) && diff.size() < 600; ++k) {
          const int rv = k < r.size() ? r[k] : -1, ev = k < e.bytes.size() ? e.bytes[k] : -1;
          if (rv != ev) {
            char buf[48];
            std::snprintf(buf, sizeof buf, " [%zu] rtl %02x model %02x", k, rv & 0xFF, ev & 0xFF);
            diff += buf;
          }
        }
        ADD_FAILURE() << what << ": reply differs (rtl " << r.size() << " bytes, model "
                      << e.bytes.size() << " bytes):" << diff;
        ok = false;
      }
    }
    return ok;
  }

  model::Drop lastDrop() const { return last_drop_; }

 private:
  struct Frame {
    std::vector<std::uint8_t> bytes;
    bool bad = false;
  };
  struct Expected {
    std::vector<std::uint8_t> bytes;
    int total_off = -1;
    std::uint64_t first_beat = 0;
    std::uint16_t rx_time = 0;
    std::vector<std::pair<std::size_t, std::size_t>> mask;  ///< reply bytes of RUN registers
  };

  /// The reply bytes that hold RUN registers (which move every cycle; docs/board.md section 8) for
  /// a quadlet read, or a block read away from the real-time block.
  static std::vector<std::pair<std::size_t, std::size_t>> freeRunningBytes(
      const std::vector<std::uint8_t>& req, const std::vector<std::uint8_t>& reply) {
    std::vector<std::pair<std::size_t, std::size_t>> m;
    if (req.size() < 14 || reply.size() < 14) return m;
    const bool raw = (req[12] & 0xFC) == 0;
    const std::size_t base =
        raw ? 14 : 42;  // FwCtrl of the request; the reply payload is there too
    if (req.size() < base + 2 + 16) return m;
    const std::uint8_t* q = &req[base + 2];
    const unsigned tcode = q[3] >> 4;
    const auto addr = static_cast<std::uint16_t>(q[10] << 8 | q[11]);
    if (reply.size() < base + 8 + 20) return m;  // extra-data-only: no register data
    std::size_t n = 1, data_at = base + 12;
    if (tcode == 5) {
      if (addr == 0) return m;  // the real-time block: exact (snapshot at the decision cycle)
      n = static_cast<std::size_t>(q[12] << 8 | q[13]) / 4;
      data_at = base + 20;
    } else if (tcode != 4) {
      return m;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const auto a = static_cast<std::uint16_t>(addr + i);
      if ((a & 0xF000) == 0 && ((a >> 4) & 0xF) >= 1 && ((a >> 4) & 0xF) <= 8 && (a & 0xF) == 10) {
        m.push_back({data_at + 4 * i, data_at + 4 * i + 4});
      }
    }
    return m;
  }
  Sim rtl_;
  model::EncBank enc_;
  model::BoardCore core_;
  std::uint32_t a_ = 0, b_ = 0, i_ = 0;
  std::uint16_t sw_ = 0;
  std::uint32_t digin_last_ = 0, digin_prev_ = 0;  // raw DIGIN of the last two ticked cycles
  std::deque<Frame> frames_;
  std::deque<model::EncWrite> pending_;
  model::PromIf prom_;
  std::deque<model::PromWrite> prom_pending_;
  std::deque<Expected> expected_;
  std::size_t processed_ = 0;
  std::uint64_t steps_ = 0;
  model::Drop last_drop_ = model::Drop::kNone;
};

using CoreHarness = BasicCoreHarness<rtl::BoardCoreSim, model::InterfaceBoard::kEightChannel>;
using QlaCoreHarness = BasicCoreHarness<rtl::BoardCoreQlaSim, model::InterfaceBoard::kQla>;

}  // namespace petmoco::test
