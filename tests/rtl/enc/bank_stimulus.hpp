// SPDX-License-Identifier: MIT
// Randomized stimulus of the 8-channel encoder bank: eight independent channel stimuli
// (enc_stimulus.hpp) and random bus traffic (writes near the count wrap, reads of every address,
// snapshots), and how to apply one cycle of it to a Verilated bank.
#pragma once

#include <verilated.h>

#include <array>
#include <cstdint>
#include <memory>
#include <random>

#include "enc_stimulus.hpp"
#include "petmoco/model/enc_bank.hpp"

namespace petmoco::test {

inline constexpr int kBankChannels = 8;

/// One cycle's inputs on a Verilated bank (the restructured one or the frozen copy; the
/// restructured bank's skip_i is set by the caller).
template <class Top>
void applyBankInputs(Top& top, const model::EncBankInputs& in) {
  top.rst_i = in.rst;
  top.enc_a_i = static_cast<CData>(in.a);
  top.enc_b_i = static_cast<CData>(in.b);
  top.enc_i_i = static_cast<CData>(in.index);
  top.reg_wen_i = in.reg_wen;
  top.reg_waddr_i = in.reg_waddr;
  top.reg_wdata_i = in.reg_wdata;
  top.reg_raddr_i = in.reg_raddr;
  top.snap_i = in.snap;
  top.snap_raddr_i = in.snap_raddr;
}

/// Drives the bank with eight independent channel stimuli and random bus traffic.
class BankStimulus {
 public:
  /// `address_change_rate`: probability per cycle that the read addresses change (1: every cycle;
  /// lower rates leave runs of identical inputs for the skipping tests).
  BankStimulus(std::uint64_t seed, double write_rate, double snap_rate,
               double address_change_rate = 1.0, const StimulusRates& motion = StimulusRates{})
      : rng_(seed ^ 0xBA4Cull),
        write_rate_(write_rate),
        snap_rate_(snap_rate),
        address_change_rate_(address_change_rate) {
    StimulusRates rates = motion;
    rates.load = 0.0;  // writes come through the register bus below
    rates.ctrl = 0.0;
    for (int k = 0; k < kBankChannels; ++k) {
      rates.reset = k == 0 ? motion.reset : 0.0;  // one reset line for the bank
      channels_[k] = std::make_unique<ChannelStimulus>(seed * 131 + k, 9, rates);
    }
  }

  model::EncBankInputs next() {
    model::EncBankInputs in;
    for (int k = 0; k < kBankChannels; ++k) {
      const ChannelCycle c = channels_[k]->next();
      in.a |= static_cast<std::uint32_t>(c.a) << k;
      in.b |= static_cast<std::uint32_t>(c.b) << k;
      in.index |= static_cast<std::uint32_t>(c.index) << k;
      if (k == 0) in.rst = c.rst;
    }
    if (unit_(rng_) < write_rate_) {
      in.reg_wen = true;
      in.reg_waddr = randomAddress();
      in.reg_wdata = static_cast<std::uint32_t>(rng_());
      if (unit_(rng_) < 0.3) in.reg_wdata = 0xFFFFF0u + (in.reg_wdata & 0xF);  // near the wrap
    }
    if (address_change_rate_ >= 1.0 || unit_(rng_) < address_change_rate_) {
      raddr_ = randomAddress();
      snap_raddr_ = static_cast<std::uint8_t>(rng_() % 64);  // 48..63 are past the end
    }
    in.reg_raddr = raddr_;
    in.snap = unit_(rng_) < snap_rate_;
    in.snap_raddr = snap_raddr_;
    return in;
  }

 private:
  std::uint8_t randomAddress() {
    static constexpr std::uint8_t kOffsets[] = {4, 5, 6, 7, 9, 10, 11, 12};
    if (unit_(rng_) < 0.8) {
      const auto ch = static_cast<std::uint8_t>(1 + rng_() % kBankChannels);
      return static_cast<std::uint8_t>((ch << 4) | kOffsets[rng_() % 8]);
    }
    return static_cast<std::uint8_t>(rng_());
  }

  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  double write_rate_, snap_rate_, address_change_rate_;
  std::uint8_t raddr_ = 0, snap_raddr_ = 0;
  std::array<std::unique_ptr<ChannelStimulus>, kBankChannels> channels_;
};

/// Whether two cycles' inputs are the same (so that one evaluation may stand for both).
inline bool sameInputs(const model::EncBankInputs& x, const model::EncBankInputs& y) {
  return x.rst == y.rst && x.a == y.a && x.b == y.b && x.index == y.index &&
         x.reg_wen == y.reg_wen && x.reg_waddr == y.reg_waddr && x.reg_wdata == y.reg_wdata &&
         x.reg_raddr == y.reg_raddr && x.snap == y.snap && x.snap_raddr == y.snap_raddr;
}

}  // namespace petmoco::test
