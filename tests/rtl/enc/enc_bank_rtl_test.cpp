// SPDX-License-Identifier: MIT
// The 8-channel encoder bank RTL against its reference model: register writes and reads through
// the bus, the one-clock snapshot and its read port, compared every cycle.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <random>

#include "Venc_bank.h"
#include "Venc_bank___024root.h"
#include "bank_stimulus.hpp"
#include "petmoco/model/enc_bank.hpp"
#include "petmoco/proto/registers.hpp"
#include "petmoco/rtl/rtl_sim.hpp"
#include "rtl_test_env.hpp"

namespace petmoco::test {
namespace {

constexpr int kChannels = kBankChannels;
using Sim = rtl::RtlSim<Venc_bank>;

void apply(Venc_bank& top, const model::EncBankInputs& in) {
  applyBankInputs(top, in);
  top.skip_i = 0;
}

std::uint64_t runBank(std::uint64_t seed, std::uint64_t cycles, double write_rate,
                      double snap_rate) {
  Sim sim(static_cast<std::uint32_t>(seed));
  model::EncBank ref(kChannels);
  BankStimulus stim(seed, write_rate, snap_rate);
  model::EncBankInputs rst;
  rst.rst = true;
  for (int i = 0; i < 2; ++i) {
    apply(sim.top(), rst);
    sim.tick();
    ref.step(rst);
  }
  for (std::uint64_t n = 0; n < cycles; ++n) {
    const auto in = stim.next();
    apply(sim.top(), in);
    sim.tick();
    ref.step(in);
    if (sim.top().reg_rdata_o != ref.regRdata() || sim.top().snap_rdata_o != ref.snapRdata()) {
      ADD_FAILURE() << "seed " << seed << " cycle " << n << ": reg_rdata rtl "
                    << hex(sim.top().reg_rdata_o) << " model " << hex(ref.regRdata())
                    << " (raddr 0x" << std::hex << int(in.reg_raddr) << "), snap_rdata rtl "
                    << hex(sim.top().snap_rdata_o) << " model " << hex(ref.snapRdata())
                    << " (snap_raddr " << std::dec << int(in.snap_raddr) << ")";
      return n;
    }
  }
  return cycles;
}

TEST(EncBankRtl, MatchesModelEveryCycleOnRandomizedMotionAndBusTraffic) {
  const std::uint64_t compared = runBank(baseSeed() + 1000, cycleBudget(1'500'000), 2e-4, 2e-3);
  std::printf("compared %llu cycles\n", static_cast<unsigned long long>(compared));
}

TEST(EncBankRtl, MatchesModelUnderWriteAndSnapshotStorm) {
  const std::uint64_t compared = runBank(baseSeed() + 2000, cycleBudget(500'000), 0.05, 0.2);
  std::printf("compared %llu cycles\n", static_cast<unsigned long long>(compared));
}

// Directed, with values written by hand from docs/rtl.md: after reset every channel's ENC_DATA
// reads 0x00800000, ENC_LOAD 0x00800000, QTR1/QTR5 0x83FFFFFF, PERIOD 0x8BFFFFFF; channel 0
// and 9..15 read 0.
TEST(EncBankRtl, ReadMuxAfterResetGivesDocumentedValues) {
  Sim sim(3);
  apply(sim.top(), model::EncBankInputs{});  // inputs start random: drive every one
  sim.reset(2);
  auto read = [&](std::uint16_t addr) {
    sim.top().reg_raddr_i = static_cast<CData>(addr & 0xFF);
    sim.tick();  // registered: valid after one edge
    return static_cast<std::uint32_t>(sim.top().reg_rdata_o);
  };
  for (int ch = 1; ch <= kChannels; ++ch) {
    EXPECT_EQ(read(proto::channelAddress(ch, proto::enc_reg::kData)), 0x00800000u) << ch;
    EXPECT_EQ(read(proto::channelAddress(ch, proto::enc_reg::kLoad)), 0x00800000u) << ch;
    EXPECT_EQ(read(proto::channelAddress(ch, proto::enc_reg::kQtr5)), 0x83FFFFFFu) << ch;
    EXPECT_EQ(read(proto::channelAddress(ch, proto::enc_reg::kQtr1)), 0x83FFFFFFu) << ch;
    // PERIOD: overflow (queue flags), partial; sum of four 0x3FFFFFF saturates to 0x3FFFFFF.
    EXPECT_EQ(read(proto::channelAddress(ch, proto::enc_reg::kPeriod)), 0x8BFFFFFFu) << ch;
    EXPECT_EQ(read(proto::channelAddress(ch, proto::enc_reg::kIndexLatch)), 0u) << ch;
    EXPECT_EQ(read(proto::channelAddress(ch, 8)), 0u) << ch;  // DOUT_CTRL: not in this bank
  }
  for (int ch : {0, 9, 10, 15}) {
    EXPECT_EQ(read(static_cast<std::uint8_t>(ch << 4 | proto::enc_reg::kData)), 0u) << ch;
  }
}

}  // namespace
}  // namespace petmoco::test
