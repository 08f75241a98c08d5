// SPDX-License-Identifier: MIT
// The Verilated board core as a cosim::CoreBackend (link petmoco_sim_cosim_rtl; needs
// PETMOCO_BUILD_RTL_SIM): one tick per sysclk with the encoder lines set before every edge.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "petmoco/cosim/core_transport.hpp"
#include "petmoco/rtl/board_core_sim.hpp"

namespace petmoco::cosim {

class RtlCore final : public CoreBackend {
 public:
  static constexpr std::uint64_t kMaxCyclesPerFrame = 200000;

  /// `seed` randomizes the RTL's power-up register state.
  explicit RtlCore(int board_id, PositionSource positions = {}, std::int64_t counts_per_rev = 3000,
                   std::uint32_t seed = 1)
      : sim_(seed, board_id), positions_(std::move(positions)), counts_per_rev_(counts_per_rev) {
    base_ = sim_.cycle();
  }

  const char* name() const override { return "rtl"; }
  /// Cycles since the end of the harness's reset.
  std::uint64_t cycle() const override { return sim_.cycle() - base_; }
  void advance(std::uint64_t n) override {
    for (std::uint64_t i = 0; i < n; ++i) tick();
  }
  bool exchange(const std::vector<std::uint8_t>& frame,
                std::vector<std::vector<std::uint8_t>>& replies) override {
    sim_.send(frame);
    bool idle = false;
    for (std::uint64_t n = 0; n < kMaxCyclesPerFrame; ++n) {
      tick();
      if (n >= 2 && sim_.idle()) {
        idle = true;
        break;
      }
    }
    auto& out = sim_.replies();
    while (!out.empty()) {
      replies.push_back(std::move(out.front().bytes));
      out.pop_front();
    }
    sim_.taken().clear();
    return idle;
  }

  rtl::BoardCoreSim& sim() { return sim_; }

 private:
  void tick() {
    const Lines l = linesAt(positions_, cycle(), counts_per_rev_);
    auto& t = sim_.top();
    t.enc_a_i = l.a;
    t.enc_b_i = l.b;
    t.enc_i_i = l.index;
    sim_.tick();
  }

  rtl::BoardCoreSim sim_;
  PositionSource positions_;
  std::int64_t counts_per_rev_;
  std::uint64_t base_ = 0;
};

}  // namespace petmoco::cosim
