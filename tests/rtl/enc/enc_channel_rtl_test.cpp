// SPDX-License-Identifier: MIT
// The encoder channel RTL against its C++ reference model, every register every cycle.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "Venc_channel.h"
#include "Venc_channel___024root.h"
#include "enc_stimulus.hpp"
#include "petmoco/model/enc_channel.hpp"
#include "petmoco/rtl/rtl_sim.hpp"
#include "rtl_test_env.hpp"

namespace petmoco::test {
namespace {

using Sim = rtl::RtlSim<Venc_channel>;

void apply(Venc_channel& top, const model::EncChannelInputs& in) {
  top.rst_i = in.rst;
  top.enc_a_i = in.a;
  top.enc_b_i = in.b;
  top.enc_i_i = in.index;
  top.load_i = in.load;
  top.load_value_i = in.load_value & 0xFFFFFFu;
  top.ctrl_we_i = in.ctrl_we;
  top.ctrl_arm_i = (in.ctrl_wdata >> 8) & 1u;
  top.ctrl_clear_i = in.ctrl_wdata & 1u;
}

/// The cycle's inputs for both. The channel sits on the bank's register bus, which carries one
/// write per cycle (enc_channel_top.v): in the rare cycle with both writes, the INDEX_STATUS write
/// is dropped for both.
model::EncChannelInputs toModel(const ChannelCycle& c) {
  model::EncChannelInputs in;
  in.rst = c.rst;
  in.a = c.a;
  in.b = c.b;
  in.index = c.index;
  in.load = c.load;
  in.load_value = c.load_value & 0xFFFFFFu;
  in.ctrl_we = c.ctrl_we && !c.load;
  in.ctrl_wdata = c.ctrl_wdata;
  return in;
}

/// True when every register view agrees (the fast check made every cycle).
bool equal(const Venc_channel& top, const model::EncChannel& ref) {
  return top.enc_load_o == ref.encLoad() && top.enc_data_o == ref.encData() &&
         top.period_o == ref.period() && top.qtr1_o == ref.qtr1() && top.qtr5_o == ref.qtr5() &&
         top.run_o == ref.run() && top.index_latch_o == ref.indexLatch() &&
         top.index_status_o == ref.indexStatus();
}

/// Names every register view that differs; empty when all agree.
std::string compare(Venc_channel& top, const model::EncChannel& ref) {
  struct Field {
    const char* name;
    std::uint32_t rtl, model;
  };
  const Field fields[] = {
      {"ENC_LOAD", top.enc_load_o, ref.encLoad()},
      {"ENC_DATA", top.enc_data_o, ref.encData()},
      {"PERIOD", top.period_o, ref.period()},
      {"QTR1", top.qtr1_o, ref.qtr1()},
      {"QTR5", top.qtr5_o, ref.qtr5()},
      {"RUN", top.run_o, ref.run()},
      {"INDEX_LATCH", top.index_latch_o, ref.indexLatch()},
      {"INDEX_STATUS", top.index_status_o, ref.indexStatus()},
  };
  std::string diff;
  for (const auto& f : fields) {
    if (f.rtl != f.model)
      diff += std::string(" ") + f.name + ": rtl " + hex(f.rtl) + " model " + hex(f.model);
  }
  return diff;
}

/// How often the ugly cases actually happened in a run, read off the reference model's register
/// views: a randomized comparison only counts if the stimulus reached them.
struct Coverage {
  std::uint64_t counts = 0, reversals = 0, illegal = 0, overflows = 0, index_edges = 0;
  std::uint64_t homings = 0, loads = 0, dir_change_periods = 0, resets = 0;
  std::uint32_t last_data = 0, last_status = 0, last_qtr1 = 0;

  void observe(const model::EncChannel& ref, const model::EncChannelInputs& in) {
    const std::uint32_t data = ref.encData(), status = ref.indexStatus(), qtr1 = ref.qtr1();
    if ((data & 0xFFFFFFu) != (last_data & 0xFFFFFFu) && !in.load) ++counts;
    if ((data & (1u << 24)) && !(last_data & (1u << 24))) ++overflows;
    if ((status >> 16) != (last_status >> 16) && (status >> 16) != 0) ++illegal;
    if ((status & 0xFu) != (last_status & 0xFu) && (status & 0xFu) != 0) ++index_edges;
    if ((status & 0x200u) && !(last_status & 0x200u)) ++homings;
    if (qtr1 != last_qtr1 && ((qtr1 >> 30) & 1u) != ((last_qtr1 >> 30) & 1u)) ++reversals;
    if (ref.period() & (1u << 29)) ++dir_change_periods;
    if (in.load) ++loads;
    if (in.rst) ++resets;
    last_data = data;
    last_status = status;
    last_qtr1 = qtr1;
  }

  void expectAllReached() const {
    EXPECT_GT(counts, 1000u);
    EXPECT_GT(reversals, 100u);
    EXPECT_GT(illegal, 0u);
    EXPECT_GT(overflows, 0u);
    EXPECT_GT(index_edges, 10u);
    EXPECT_GT(homings, 0u);
    EXPECT_GT(loads, 0u);
    EXPECT_GT(dir_change_periods, 0u);
    std::printf(
        "coverage: counts %llu reversals %llu illegal %llu overflows %llu index %llu "
        "homings %llu loads %llu resets %llu\n",
        static_cast<unsigned long long>(counts), static_cast<unsigned long long>(reversals),
        static_cast<unsigned long long>(illegal), static_cast<unsigned long long>(overflows),
        static_cast<unsigned long long>(index_edges), static_cast<unsigned long long>(homings),
        static_cast<unsigned long long>(loads), static_cast<unsigned long long>(resets));
  }
};

/// Runs `cycles` randomized cycles from `seed`, comparing after every edge. Returns cycles
/// compared.
std::uint64_t runRandomized(std::uint64_t seed, std::uint64_t cycles, const StimulusRates& rates,
                            Coverage& coverage) {
  Sim sim(static_cast<std::uint32_t>(seed));
  model::EncChannel ref;
  ChannelStimulus stim(seed, 9, rates);
  // Power-on: random RTL state; both are reset for two edges.
  model::EncChannelInputs rst;
  rst.rst = true;
  for (int i = 0; i < 2; ++i) {
    apply(sim.top(), rst);
    sim.tick();
    ref.step(rst);
  }
  for (std::uint64_t n = 0; n < cycles; ++n) {
    const auto in = toModel(stim.next());
    apply(sim.top(), in);
    sim.tick();
    ref.step(in);
    coverage.observe(ref, in);
    if (!equal(sim.top(), ref)) {
      ADD_FAILURE() << "seed " << seed << " cycle " << n << ":" << compare(sim.top(), ref);
      return n;
    }
  }
  return cycles;
}

TEST(EncChannelRtl, MatchesModelEveryCycleOnRandomizedMotion) {
  const std::uint64_t per_seed = cycleBudget(1'500'000);
  std::uint64_t compared = 0;
  Coverage coverage;
  for (std::uint64_t s = 0; s < 4; ++s) {
    compared += runRandomized(baseSeed() + s, per_seed, StimulusRates{}, coverage);
  }
  coverage.expectAllReached();
  RecordProperty("compared_cycles", std::to_string(compared));
  std::printf("compared %llu cycles\n", static_cast<unsigned long long>(compared));
}

TEST(EncChannelRtl, MatchesModelUnderHeavyGlitchesAndJunk) {
  StimulusRates rates;
  rates.glitch = 2e-3;
  rates.jump = 2e-4;
  rates.stray_index = 2e-4;
  rates.load = 1e-4;
  rates.ctrl = 1e-4;
  rates.reset = 1e-5;
  Coverage coverage;
  const std::uint64_t compared =
      runRandomized(baseSeed() + 100, cycleBudget(1'000'000), rates, coverage);
  coverage.expectAllReached();
  std::printf("compared %llu cycles\n", static_cast<unsigned long long>(compared));
}

// 26-bit saturation of the running counter needs 2^26 cycles of silence (1.37 s of sysclk).
TEST(EncChannelRtl, MatchesModelThroughRunCounterSaturation) {
  Sim sim(7);
  model::EncChannel ref;
  ChannelStimulus stim(77, 9, StimulusRates{0, 0, 0, 0, 0, 0});
  model::EncChannelInputs rst;
  rst.rst = true;
  apply(sim.top(), rst);
  sim.tick();
  ref.step(rst);
  // Some motion first, so the queue holds real quarters, then a long dwell, then motion again.
  const std::uint64_t dwell = (1ull << 26) + 5000;
  std::uint64_t n = 0;
  for (; n < 300'000; ++n) {
    const auto in = toModel(stim.next());
    apply(sim.top(), in);
    sim.tick();
    ref.step(in);
    ASSERT_TRUE(equal(sim.top(), ref)) << "cycle " << n << compare(sim.top(), ref);
  }
  stim.dwell(static_cast<std::int64_t>(dwell));
  for (std::uint64_t k = 0; k < dwell + 300'000; ++k, ++n) {
    const auto in = toModel(stim.next());
    apply(sim.top(), in);
    sim.tick();
    ref.step(in);
    ASSERT_TRUE(equal(sim.top(), ref)) << "cycle " << n << compare(sim.top(), ref);
    if (k == dwell - 1000) {
      // Deep in the dwell the running counter has saturated: RUN[31] set, count 0x3FFFFFF.
      EXPECT_EQ(sim.top().run_o & 0x83FFFFFFu, 0x83FFFFFFu) << hex(sim.top().run_o);
    }
  }
  ASSERT_EQ(compare(sim.top(), ref), "");
}

}  // namespace
}  // namespace petmoco::test
