// SPDX-License-Identifier: MIT
// Drives a Verilated board core (either build: board_core_sim.hpp, board_core_qla_sim.hpp):
// frames in on the receive stream (optionally with idle beats), replies collected from the
// transmit stream (optionally with back-pressure), one sysclk cycle per tick, with the cycle of
// every beat recorded for timing checks; and quiet stretches run with quiet-cycle skipping
// (runQuiet, docs/rtl.md "Skipping quiet cycles").
#pragma once

#include <algorithm>
#include <cstdint>
#include <deque>
#include <random>
#include <utility>
#include <vector>

#include "petmoco/rtl/rtl_sim.hpp"

namespace petmoco::rtl {

/// `Top`: a Verilated board_core (include its V<prefix>.h and V<prefix>___024root.h first).
template <class Top>
class BasicBoardCoreSim {
 public:
  /// A frame the core took: the cycles of its first and last beats.
  struct Taken {
    std::uint64_t first_beat = 0;
    std::uint64_t last_beat = 0;
  };
  /// A frame the core sent, with the cycle of its first beat.
  struct Sent {
    std::vector<std::uint8_t> bytes;
    std::uint64_t first_beat = 0;
  };

  explicit BasicBoardCoreSim(std::uint32_t seed, int board_id = 0) : sim_(seed), rng_(seed) {
    auto& t = sim_.top();
    t.board_id_i = static_cast<CData>(board_id & 0xF);
    t.s_rx_tvalid = 0;
    t.s_rx_tdata = 0;
    t.s_rx_tlast = 0;
    t.s_rx_tuser = 0;
    t.m_tx_tready = 1;
    t.enc_a_i = 0;
    t.enc_b_i = 0;
    t.enc_i_i = 0;
    t.sw_i = 0;
    t.eth_init_ok_i = 1;
    t.eth_link_i = 1;
    t.skip_i = 0;
    sim_.reset(4);
  }

  Top& top() { return sim_.top(); }
  std::uint64_t cycle() const { return sim_.cycles(); }

  /// Probability that a beat of the receive stream is held back (tvalid low) / that the
  /// transmit stream is stalled (tready low) in a cycle.
  void setGaps(double p) { gap_ = p; }
  void setBackPressure(double p) { stall_ = p; }

  /// Queue a frame; `bad` sets tuser on its last byte (the MAC saw a bad FCS).
  void send(std::vector<std::uint8_t> frame, bool bad = false) {
    queue_.push_back({std::move(frame), bad});
  }

  /// One cycle: present the next beat (if any), take the reply beat (if any), then the edge.
  void tick() {
    auto& t = sim_.top();
    const bool offer = !queue_.empty() && !(gap_ > 0 && unit_(rng_) < gap_);
    if (offer) {
      const auto& f = queue_.front();
      t.s_rx_tvalid = 1;
      t.s_rx_tdata = f.bytes[pos_];
      t.s_rx_tlast = pos_ + 1 == f.bytes.size();
      t.s_rx_tuser = t.s_rx_tlast && f.bad;
    } else {
      t.s_rx_tvalid = 0;
      t.s_rx_tlast = 0;
      t.s_rx_tuser = 0;
    }
    t.m_tx_tready = !(stall_ > 0 && unit_(rng_) < stall_);
    last_a_ = t.enc_a_i;
    last_b_ = t.enc_b_i;
    last_i_ = t.enc_i_i;
    last_sw_ = t.sw_i;
    last_edge_quiet_ = !offer && t.m_tx_tready;
    // Handshakes as the edge will see them (the ready/valid outputs depend only on registers).
    const bool rx_beat = offer && t.s_rx_tready;
    const bool tx_beat = t.m_tx_tvalid && t.m_tx_tready;
    if (tx_beat) {
      if (!in_reply_) {
        out_.push_back({{}, sim_.cycles()});
        in_reply_ = true;
      }
      out_.back().bytes.push_back(t.m_tx_tdata);
      if (t.m_tx_tlast) in_reply_ = false;
    }
    if (rx_beat) {
      if (pos_ == 0) taken_.push_back({sim_.cycles(), 0});
      if (++pos_ == queue_.front().bytes.size()) {
        taken_.back().last_beat = sim_.cycles();
        queue_.pop_front();
        pos_ = 0;
      }
    }
    sim_.tick();
  }

  /// Runs `n` cycles with the encoder lines as set and no frame coming in (nothing may be queued
  /// to merge cycles). While the core reports settled_o and its inputs are those of the last edge,
  /// one evaluation stands for up to quiet_o + 1 cycles (the core's skip input); otherwise, and
  /// with idle beats or back-pressure set, cycle by cycle. Every evaluated cycle is the cycle the
  /// core would reach edge by edge (tests/rtl/core/core_skip_test.cpp). Returns the evaluations.
  std::uint64_t runQuiet(std::uint64_t n) {
    auto& t = sim_.top();
    std::uint64_t evals = 0;
    while (n > 0) {
      const bool held = last_edge_quiet_ && t.enc_a_i == last_a_ && t.enc_b_i == last_b_ &&
                        t.enc_i_i == last_i_ && t.sw_i == last_sw_;
      if (held && t.settled_o && queue_.empty() && !in_reply_ && gap_ <= 0 && stall_ <= 0) {
        const std::uint64_t extra = std::min<std::uint64_t>(n - 1, t.quiet_o);
        t.s_rx_tvalid = 0;
        t.s_rx_tlast = 0;
        t.s_rx_tuser = 0;
        t.m_tx_tready = 1;
        t.skip_i = static_cast<IData>(extra);
        sim_.tickMerged(extra);
        t.skip_i = 0;
        n -= extra + 1;
      } else {
        tick();
        --n;
      }
      ++evals;
    }
    return evals;
  }

  /// Nothing queued, nothing being sent, and the core ready for the next frame.
  bool idle() {
    return queue_.empty() && !in_reply_ && sim_.top().s_rx_tready && !sim_.top().m_tx_tvalid;
  }

  /// Tick until idle (at least `min_cycles`); false if `max_cycles` pass first.
  bool runUntilIdle(std::uint64_t max_cycles = 200000, std::uint64_t min_cycles = 2) {
    for (std::uint64_t n = 0; n < max_cycles; ++n) {
      tick();
      if (n + 1 >= min_cycles && idle()) return true;
    }
    return false;
  }

  std::deque<Sent>& replies() { return out_; }
  std::vector<Taken>& taken() { return taken_; }

 private:
  struct Frame {
    std::vector<std::uint8_t> bytes;
    bool bad = false;
  };
  RtlSim<Top> sim_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  double gap_ = 0.0, stall_ = 0.0;
  std::deque<Frame> queue_;
  std::size_t pos_ = 0;
  bool in_reply_ = false;
  // the inputs of the last edge: lines, and whether no beat was offered and tready was high
  CData last_a_ = 0, last_b_ = 0, last_i_ = 0;
  SData last_sw_ = 0;
  bool last_edge_quiet_ = false;
  std::deque<Sent> out_;
  std::vector<Taken> taken_;
};

}  // namespace petmoco::rtl
