// SPDX-License-Identifier: MIT
// Speed of the Verilated board core, side by side with the frozen copy of the core from before the
// simulation-speed restructuring (tests/rtl/frozen, driven as it was: two evaluations per cycle),
// in simulated sysclk cycles per second and as a multiple of real time (49.152 MHz). The traffic
// is what the host sends: a 60-quadlet real-time block read every millisecond. Two line stimuli:
// all eight strings moving fast with every cycle evaluated, and head-like motion, where the
// restructured core runs behind cosim's board stepper (as in petmoco-vboard and the co-simulation)
// and skips quiet cycles.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

#include "Vboard_core.h"
#include "Vboard_core___024root.h"
#include "Vfrozen_board_core.h"
#include "Vfrozen_board_core___024root.h"
#include "petmoco/cosim/board_stepper.hpp"
#include "petmoco/proto/packet.hpp"
#include "petmoco/rtl/rtl_sim.hpp"
#include "petmoco/simnet/eth_frame.hpp"
#include "rtl_lines.hpp"

namespace {

using petmoco::bench::headMotion;
using petmoco::bench::kStimulusCycles;
using petmoco::bench::kSysclkHz;
using petmoco::bench::report;
using petmoco::bench::stimulus;

constexpr int kBoard = 2;
constexpr std::uint64_t kCyclesPerRead = 49152;  // 1 kHz

/// The host's real-time read: a 60-quadlet block read of address 0 over UDP.
const std::vector<std::uint8_t>& blockRead() {
  static const std::vector<std::uint8_t> frame = [] {
    std::uint8_t req[64];
    petmoco::proto::RequestHeader h;
    h.fw_flags = petmoco::proto::kFwCtrlNoForward;
    h.node = kBoard;
    const auto r = petmoco::proto::encodeBlockRead(req, sizeof req, h, 60 * 4);
    const petmoco::simnet::Mac host{0x02, 0x00, 0x00, 0x00, 0x00, 0x01};
    return petmoco::simnet::padded(petmoco::simnet::udpFrame(
        petmoco::simnet::boardMac(kBoard), host, petmoco::simnet::ip4(169, 254, 0, 1),
        petmoco::simnet::ip4(169, 254, 0, 100), 40000, petmoco::proto::kUdpPort,
        std::vector<std::uint8_t>(req, req + r.size)));
  }();
  return frame;
}

/// Quiet-cycle skipping off (the frozen core has no skip input).
void noSkip(Vboard_core& t) { t.skip_i = 0; }
void noSkip(Vfrozen_board_core&) {}

/// A Verilated core (restructured or frozen) driven cycle by cycle: a block read offered every
/// kCyclesPerRead cycles, byte by byte as the core takes it, the reply taken at once.
template <class Top>
class EveryCycleCore {
 public:
  explicit EveryCycleCore(bool two_evals) : sim_(1) {
    auto& t = sim_.top();
    t.board_id_i = kBoard;
    t.m_tx_tready = 1;
    t.eth_init_ok_i = 1;
    t.eth_link_i = 1;
    t.s_rx_tvalid = 0;
    t.s_rx_tlast = 0;
    t.s_rx_tuser = 0;
    t.s_rx_tdata = 0;
    t.enc_a_i = 0;
    t.enc_b_i = 0;
    t.enc_i_i = 0;
    noSkip(t);
    sim_.setTwoEvalsPerCycle(two_evals);
    sim_.reset(4);
  }
  Top& top() { return sim_.top(); }

  void cycle(std::uint8_t a, std::uint8_t b, std::uint8_t i) {
    auto& t = sim_.top();
    if (++since_read_ == kCyclesPerRead) {
      since_read_ = 0;
      pos_ = 0;
    }
    const auto& f = blockRead();
    const bool offer = pos_ < f.size();
    t.s_rx_tvalid = offer;
    t.s_rx_tdata = offer ? f[pos_] : 0;
    t.s_rx_tlast = offer && pos_ + 1 == f.size();
    if (offer && t.s_rx_tready) ++pos_;
    reply_bytes_ += t.m_tx_tvalid;
    t.enc_a_i = a;
    t.enc_b_i = b;
    t.enc_i_i = i;
    sim_.tick();
  }
  std::uint64_t replyBytes() const { return reply_bytes_; }

 private:
  petmoco::rtl::RtlSim<Top> sim_;
  std::uint64_t since_read_ = kCyclesPerRead - 100;
  std::size_t pos_ = ~std::size_t{0};
  std::uint64_t reply_bytes_ = 0;
};

template <class Top>
void coreMoving(benchmark::State& state, bool two_evals) {
  const auto& lines = stimulus();
  EveryCycleCore<Top> core(two_evals);
  std::uint64_t cycles = 0;
  std::size_t n = 0;
  for (auto _ : state) {
    for (int k = 0; k < 4096; ++k, n = (n + 1) & (kStimulusCycles - 1)) {
      core.cycle(lines[n].a, lines[n].b, lines[n].i);
    }
    cycles += 4096;
  }
  if (core.replyBytes() == 0 && cycles > 2 * kCyclesPerRead) state.SkipWithError("no reply");
  report(state, cycles);
}

void BM_RtlCoreMoving(benchmark::State& state) { coreMoving<Vboard_core>(state, false); }
BENCHMARK(BM_RtlCoreMoving)->Unit(benchmark::kMillisecond);
/// The core as it was before the restructuring, driven as it was (two evaluations per cycle).
void BM_FrozenCoreMoving(benchmark::State& state) { coreMoving<Vfrozen_board_core>(state, true); }
BENCHMARK(BM_FrozenCoreMoving)->Unit(benchmark::kMillisecond);
/// The frozen core with one evaluation per cycle: the driver's share of the speed-up.
void BM_FrozenCoreMovingOneEval(benchmark::State& state) {
  coreMoving<Vfrozen_board_core>(state, false);
}
BENCHMARK(BM_FrozenCoreMovingOneEval)->Unit(benchmark::kMillisecond);

/// headMotion() as a line source for the board stepper.
class HeadLines final : public petmoco::plant::LineSource {
 public:
  petmoco::plant::Lines linesAt(std::uint64_t cycle) override { return at(cycle).lines; }
  std::uint64_t holdUntil(std::uint64_t cycle) override {
    const auto& st = headMotion();
    const std::size_t i = index(cycle);
    return i + 1 < st.size() ? st[i + 1].start : ~std::uint64_t{0};
  }

 private:
  const petmoco::bench::Stretch& at(std::uint64_t cycle) { return headMotion()[index(cycle)]; }
  std::size_t index(std::uint64_t cycle) {
    const auto& st = headMotion();
    if (cycle < st[i_].start) i_ = 0;
    while (i_ + 1 < st.size() && st[i_ + 1].start <= cycle) ++i_;
    return i_;
  }
  std::size_t i_ = 0;
};

/// The board stepper of petmoco-vboard and the co-simulation on head-like motion with a block read
/// every millisecond (the RTL skips quiet cycles; the model for reference).
void coreHeadStepper(benchmark::State& state, petmoco::cosim::Firmware firmware) {
  const auto end = static_cast<std::uint64_t>(petmoco::bench::kHeadSeconds * kSysclkHz);
  std::uint64_t cycles = 0, replies = 0;
  for (auto _ : state) {
    HeadLines lines;
    auto board = petmoco::cosim::makeBoardStepper(firmware, kBoard, lines);
    std::vector<petmoco::cosim::CoreFrame> out;
    for (std::uint64_t c = kCyclesPerRead; c < end; c += kCyclesPerRead) {
      board->advanceTo(c);
      out.clear();
      if (!board->exchange(blockRead(), out)) state.SkipWithError("the core wedged");
      replies += out.size();
    }
    board->advanceTo(end);
    cycles += board->cycle();
  }
  if (replies == 0) state.SkipWithError("no reply");
  report(state, cycles);
}
void BM_RtlCoreHeadMotionSkipping(benchmark::State& state) {
  coreHeadStepper(state, petmoco::cosim::Firmware::kRtl);
}
BENCHMARK(BM_RtlCoreHeadMotionSkipping)->Unit(benchmark::kMillisecond);
void BM_ModelCoreHeadMotion(benchmark::State& state) {
  coreHeadStepper(state, petmoco::cosim::Firmware::kModel);
}
BENCHMARK(BM_ModelCoreHeadMotion)->Unit(benchmark::kMillisecond);

/// The same motion and reads, every cycle evaluated (the first 2^22 cycles: a full pass would
/// take minutes on the frozen core).
template <class Top>
void coreHeadEveryCycle(benchmark::State& state, bool two_evals) {
  constexpr std::uint64_t kCycles = 1u << 22;
  const auto& st = headMotion();
  std::uint64_t cycles = 0;
  for (auto _ : state) {
    EveryCycleCore<Top> core(two_evals);
    for (std::size_t i = 0; i + 1 < st.size() && st[i].start < kCycles; ++i) {
      const std::uint64_t n = std::min(st[i + 1].start, kCycles) - st[i].start;
      for (std::uint64_t k = 0; k < n; ++k) {
        core.cycle(st[i].lines.a, st[i].lines.b, st[i].lines.index);
      }
      cycles += n;
    }
  }
  report(state, cycles);
}
void BM_RtlCoreHeadMotionEveryCycle(benchmark::State& state) {
  coreHeadEveryCycle<Vboard_core>(state, false);
}
BENCHMARK(BM_RtlCoreHeadMotionEveryCycle)->Unit(benchmark::kMillisecond);
void BM_FrozenCoreHeadMotionEveryCycle(benchmark::State& state) {
  coreHeadEveryCycle<Vfrozen_board_core>(state, true);
}
BENCHMARK(BM_FrozenCoreHeadMotionEveryCycle)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
