// SPDX-License-Identifier: MIT
// The restructured board core against the frozen copy of the core as it was before the
// simulation-speed restructuring (tests/rtl/frozen), every output compared at every cycle: random
// and mutated frames with idle beats, transmit back-pressure, moving encoder lines with glitches,
// watchdog periods short enough to fire, link changes and resets. The restructuring must not
// change one bit of behaviour. Features added after the freeze (the PHY register echo, the PROM
// interface, the broadcast read) are compared against the model in core_vs_model_test.cpp instead:
// the frames here leave their registers out.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <random>
#include <vector>

#include "../enc/rtl_test_env.hpp"
#include "Vboard_core.h"
#include "Vboard_core___024root.h"
#include "Vfrozen_board_core.h"
#include "Vfrozen_board_core___024root.h"
#include "core_frames.hpp"
#include "petmoco/plant/string_encoder.hpp"
#include "petmoco/rtl/rtl_sim.hpp"

namespace petmoco::test {
namespace {

constexpr int kBoard = 3;

/// One cycle's inputs of the core.
struct CoreIn {
  bool rst = false;
  std::uint8_t rx_tdata = 0;
  bool rx_tvalid = false, rx_tlast = false, rx_tuser = false, tx_tready = true;
  std::uint8_t a = 0, b = 0, index = 0;
  bool init_ok = true, link = true;
};

template <class Top>
void apply(Top& t, const CoreIn& in) {
  t.rst_i = in.rst;
  t.board_id_i = kBoard;
  t.s_rx_tdata = in.rx_tdata;
  t.s_rx_tvalid = in.rx_tvalid;
  t.s_rx_tlast = in.rx_tlast;
  t.s_rx_tuser = in.rx_tuser;
  t.m_tx_tready = in.tx_tready;
  t.enc_a_i = in.a;
  t.enc_b_i = in.b;
  t.enc_i_i = in.index;
  t.eth_init_ok_i = in.init_ok;
  t.eth_link_i = in.link;
}

/// Frames for the core, offered beat by beat with idle beats, and everything else around them.
class CoreStimulus {
 public:
  explicit CoreStimulus(std::uint64_t seed) : rng_(seed) {
    fw_.node = kBoard;
    for (auto& p : pos_) p = static_cast<std::int64_t>(rng_() % 10000);
  }

  /// The inputs of the next cycle; `ready` is the core's s_rx_tready now (both cores agree).
  CoreIn next(bool ready) {
    CoreIn in;
    if (pending_beat_ && ready) advanceBeat();  // the beat offered last cycle was taken
    if (frame_.empty() && chance(1e-2)) newFrame();
    pending_beat_ = false;
    if (!frame_.empty() && !chance(0.05)) {  // a frame is offered, with idle beats
      in.rx_tvalid = true;
      in.rx_tdata = frame_[pos_in_frame_];
      in.rx_tlast = pos_in_frame_ + 1 == frame_.size();
      in.rx_tuser = in.rx_tlast && bad_;
      pending_beat_ = true;
    }
    in.tx_tready = !chance(0.2);
    // Eight strings: random walks of up to one count per 40 cycles, with glitches.
    for (int k = 0; k < 8; ++k) {
      if (chance(1.0 / 400.0)) pos_[static_cast<std::size_t>(k)] += chance(0.5) ? 1 : -1;
      auto lv = plant::levelsAt(pos_[static_cast<std::size_t>(k)], 1000);
      bool a = lv.a, b = lv.b, i = lv.index;
      if (chance(1e-4)) a = !a;
      if (chance(1e-4)) b = !b;
      in.a = static_cast<std::uint8_t>(in.a | (a ? 1u << k : 0u));
      in.b = static_cast<std::uint8_t>(in.b | (b ? 1u << k : 0u));
      in.index = static_cast<std::uint8_t>(in.index | (i ? 1u << k : 0u));
    }
    if (chance(1e-5)) link_ = !link_;
    if (chance(2e-6)) init_ok_ = !init_ok_;
    in.link = link_;
    in.init_ok = init_ok_;
    in.rst = chance(2e-7);
    if (in.rst) {
      frame_.clear();
      pending_beat_ = false;
    }
    return in;
  }

  std::uint64_t frames() const { return frames_; }

 private:
  void advanceBeat() {
    if (++pos_in_frame_ == frame_.size()) frame_.clear();
  }

  void newFrame() {
    ++frames_;
    pos_in_frame_ = 0;
    bad_ = false;
    fw_.tl = static_cast<std::uint8_t>(rng_() % 64);
    switch (rng_() % 8) {
      case 0:  // a short watchdog period, so that it fires between requests (or 0: off)
        frame_ = viaUdp(kBoard, quadWriteReq(fw_, 3, static_cast<std::uint32_t>(rng_() % 40)));
        break;
      case 1:  // power and amplifiers on (clears the watchdog flag)
        frame_ = viaUdp(kBoard, quadWriteReq(fw_, 0, 0x000F0F0Fu));
        break;
      case 2:  // the real-time block
        frame_ = viaUdp(kBoard, blockReadReq(fw_, 0, 4 * (1 + rng_() % 64)));
        break;
      default:
        // The registers changed on purpose since the freeze are left out (see fuzzFrame).
        frame_ = fuzzFrame(rng_, kBoard, fw_, bad_, /*since_freeze=*/false);
        break;
    }
  }

  bool chance(double p) { return unit_(rng_) < p; }

  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  Fw fw_;
  std::vector<std::uint8_t> frame_;
  std::size_t pos_in_frame_ = 0;
  bool bad_ = false, pending_beat_ = false, link_ = true, init_ok_ = true;
  std::int64_t pos_[8]{};
  std::uint64_t frames_ = 0;
};

template <class A, class B>
bool sameOutputs(const A& x, const B& y) {
  return x.s_rx_tready == y.s_rx_tready && x.m_tx_tvalid == y.m_tx_tvalid &&
         (!x.m_tx_tvalid || (x.m_tx_tdata == y.m_tx_tdata && x.m_tx_tlast == y.m_tx_tlast)) &&
         x.pwr_enable_o == y.pwr_enable_o && x.relay_on_o == y.relay_on_o &&
         x.amp_enable_o == y.amp_enable_o && x.wdog_timeout_o == y.wdog_timeout_o;
}

TEST(CoreFrozen, MatchesFrozenCoreEveryCycleOnRandomizedFramesAndLines) {
  const std::uint64_t cycles = test::envCount("PETMOCO_CORE_CYCLES", 3'000'000);
  rtl::RtlSim<Vboard_core> now(11);
  rtl::RtlSim<Vfrozen_board_core> frozen(12);
  frozen.setTwoEvalsPerCycle(true);
  now.top().skip_i = 0;
  CoreIn rst;
  rst.rst = true;
  for (int i = 0; i < 4; ++i) {
    apply(now.top(), rst);
    apply(frozen.top(), rst);
    now.tick();
    frozen.tick();
  }
  CoreStimulus stim(0xC0DE);
  std::uint64_t tx_beats = 0, wdog_cycles = 0;
  for (std::uint64_t n = 0; n < cycles; ++n) {
    const CoreIn in = stim.next(now.top().s_rx_tready);
    apply(now.top(), in);
    apply(frozen.top(), in);
    now.tick();
    frozen.tick();
    if (!sameOutputs(now.top(), frozen.top())) {
      FAIL() << "cycle " << n << ": rx_tready " << int(now.top().s_rx_tready) << "/"
             << int(frozen.top().s_rx_tready) << ", tx_tvalid " << int(now.top().m_tx_tvalid) << "/"
             << int(frozen.top().m_tx_tvalid) << ", tx_tdata " << int(now.top().m_tx_tdata) << "/"
             << int(frozen.top().m_tx_tdata) << ", amp " << int(now.top().amp_enable_o) << "/"
             << int(frozen.top().amp_enable_o) << ", wdog " << int(now.top().wdog_timeout_o) << "/"
             << int(frozen.top().wdog_timeout_o) << " (restructured/frozen)";
    }
    tx_beats += now.top().m_tx_tvalid && in.tx_tready;
    wdog_cycles += now.top().wdog_timeout_o;
  }
  EXPECT_GT(tx_beats, 100000u);
  EXPECT_GT(wdog_cycles, 0u);
  std::printf(
      "compared %llu cycles: %llu frames offered, %llu reply bytes, %llu cycles with the "
      "watchdog fired\n",
      static_cast<unsigned long long>(cycles), static_cast<unsigned long long>(stim.frames()),
      static_cast<unsigned long long>(tx_beats), static_cast<unsigned long long>(wdog_cycles));
}

}  // namespace
}  // namespace petmoco::test
