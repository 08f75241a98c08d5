// SPDX-License-Identifier: MIT
// Quiet-cycle skipping of the board core (docs/rtl.md, "Skipping quiet cycles"): a core run with
// BoardCoreSim::runQuiet (one evaluation for many quiet cycles) against the same core run cycle
// by cycle, with frames at the same absolute cycles and long quiet stretches between them. Both
// must send the same replies at the same cycles and show the same outputs after every stretch;
// the replies read what skipping touches: the real-time block (timestamp, encoder state, RUN),
// RUN registers, STATUS with the watchdog (short periods, so it fires in quiet stretches), the
// counters.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "../enc/rtl_test_env.hpp"
#include "core_frames.hpp"
#include "petmoco/plant/string_encoder.hpp"
#include "petmoco/rtl/board_core_sim.hpp"

namespace petmoco::test {
namespace {

constexpr int kBoard = 6;

struct Lines {
  std::uint8_t a = 0, b = 0, i = 0;
};

/// Eight channels that mostly hold still, sometimes step, sometimes run fast, sometimes glitch.
class HoldingLines {
 public:
  explicit HoldingLines(std::uint64_t seed) : rng_(seed) {}
  /// The lines from cycle `c`, and the cycle until which they hold.
  Lines at(std::uint64_t c, std::uint64_t& until) {
    if (burst_left_ > 0) {  // fast motion: a step every 13..60 cycles
      --burst_left_;
      pos_[rng_() % 8] += (rng_() & 1) ? 1 : -1;
      until = c + 13 + rng_() % 48;
    } else if (rng_() % 50 == 0) {
      burst_left_ = static_cast<int>(rng_() % 200);
      until = c + 1;
    } else {
      if (rng_() % 4 != 0) pos_[rng_() % 8] += (rng_() & 1) ? 1 : -1;
      // quiet for up to 2^21 cycles (log-uniform), sometimes a glitch of 1..3 cycles first
      until = c + (1ull << (rng_() % 22)) + rng_() % 1000;
    }
    Lines l;
    for (int k = 0; k < 8; ++k) {
      const auto lv = plant::levelsAt(pos_[static_cast<std::size_t>(k)], 500);
      l.a = static_cast<std::uint8_t>(l.a | (lv.a ? 1u << k : 0u));
      l.b = static_cast<std::uint8_t>(l.b | (lv.b ? 1u << k : 0u));
      l.i = static_cast<std::uint8_t>(l.i | (lv.index ? 1u << k : 0u));
    }
    if (rng_() % 8 == 0) {
      l.a ^= static_cast<std::uint8_t>(1u << (rng_() % 8));
      until = c + 1 + rng_() % 3;
    }
    return l;
  }

 private:
  std::mt19937_64 rng_;
  std::array<std::int64_t, 8> pos_{};
  int burst_left_ = 0;
};

std::vector<std::uint8_t> probe(std::mt19937_64& rng, Fw& fw) {
  fw.tl = static_cast<std::uint8_t>((fw.tl + 1) & 63);
  switch (rng() % 9) {
    case 0:
    case 1:
      return viaUdp(kBoard, blockReadReq(fw, 0, 4 * 60));  // the real-time block
    case 2:
      return viaUdp(kBoard, quadReadReq(fw, static_cast<std::uint16_t>(0x1A + 16 * (rng() % 8))));
    case 3:
      return viaUdp(kBoard, quadReadReq(fw, 0));  // STATUS
    case 4:  // a watchdog period of 0 (off) or 1..4095 ticks of 256 cycles
      return viaUdp(kBoard, quadWriteReq(fw, 3, static_cast<std::uint32_t>(rng() % 4096)));
    case 5:
      return viaUdp(kBoard, quadWriteReq(fw, 0, 0x000F0F0Fu));  // power on, clears the flag
    case 6:
      return viaUdp(kBoard, blockReadReq(fw, 0x4100, 4 * 22));  // the counters
    default: {
      bool bad = false;
      auto f = fuzzFrame(rng, kBoard, fw, bad);
      return f;
    }
  }
}

bool sameOutputs(Vboard_core& x, Vboard_core& y) {
  return x.s_rx_tready == y.s_rx_tready && x.m_tx_tvalid == y.m_tx_tvalid &&
         x.pwr_enable_o == y.pwr_enable_o && x.relay_on_o == y.relay_on_o &&
         x.amp_enable_o == y.amp_enable_o && x.wdog_timeout_o == y.wdog_timeout_o;
}

TEST(CoreSkip, RunQuietMatchesCycleByCycleAtEveryStretchAndReply) {
  rtl::BoardCoreSim ref(21, kBoard), skip(22, kBoard);
  HoldingLines lines(0x5C1B);
  std::mt19937_64 rng(0xF4A3);
  Fw fw{kBoard, 0, 0, proto::kFwCtrlNoForward};
  std::uint64_t c = 0, evals = 0, stretches = 0, replies = 0;
  // 1.2 s of board time (PETMOCO_CORE_CYCLES for more).
  const std::uint64_t end = test::envCount("PETMOCO_CORE_CYCLES", 60'000'000);
  std::uint64_t next_frame = 1000;
  while (c < end) {
    std::uint64_t until = 0;
    const Lines l = lines.at(c, until);
    until = std::min({until, next_frame, end});
    for (auto* s : {&ref, &skip}) {
      s->top().enc_a_i = l.a;
      s->top().enc_b_i = l.b;
      s->top().enc_i_i = l.i;
    }
    for (std::uint64_t k = c; k < until; ++k) ref.tick();
    evals += skip.runQuiet(until - c);
    ++stretches;
    c = until;
    ASSERT_EQ(ref.cycle(), skip.cycle());
    ASSERT_TRUE(sameOutputs(ref.top(), skip.top()))
        << "after the quiet stretch to cycle " << c << ": wdog " << int(ref.top().wdog_timeout_o)
        << "/" << int(skip.top().wdog_timeout_o) << " amp " << int(ref.top().amp_enable_o) << "/"
        << int(skip.top().amp_enable_o) << " pwr " << int(ref.top().pwr_enable_o) << "/"
        << int(skip.top().pwr_enable_o) << " (cycle by cycle/skipping)";
    if (c == next_frame) {
      const auto f = probe(rng, fw);
      ref.send(f);
      skip.send(f);
      // Until both are idle again, cycle by cycle with the lines held.
      do {
        ref.tick();
        skip.tick();
        ++c;
        ++evals;
        ASSERT_TRUE(sameOutputs(ref.top(), skip.top())) << "during the exchange at cycle " << c;
      } while (!(ref.idle() && skip.idle()) && c < end);
      ASSERT_EQ(ref.replies().size(), skip.replies().size()) << "cycle " << c;
      while (!ref.replies().empty()) {
        ASSERT_EQ(ref.replies().front().bytes, skip.replies().front().bytes) << "cycle " << c;
        ASSERT_EQ(ref.replies().front().first_beat, skip.replies().front().first_beat);
        ref.replies().pop_front();
        skip.replies().pop_front();
        ++replies;
      }
      ref.taken().clear();
      skip.taken().clear();
      // the next frame after 1..2^21 cycles (log-uniform)
      next_frame = c + (1ull << (rng() % 22)) + rng() % 5000;
    }
  }
  EXPECT_GT(replies, 100u);
  EXPECT_LT(evals, end / 20) << "quiet stretches should cost far fewer evaluations than cycles";
  std::printf("%llu cycles in %llu evaluations (%.0f cycles each), %llu stretches, %llu replies\n",
              static_cast<unsigned long long>(c), static_cast<unsigned long long>(evals),
              static_cast<double>(c) / static_cast<double>(evals),
              static_cast<unsigned long long>(stretches), static_cast<unsigned long long>(replies));
}

}  // namespace
}  // namespace petmoco::test
