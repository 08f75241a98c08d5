// SPDX-License-Identifier: MIT
// Encoder channel reference model: construction and the register views (docs/rtl.md §5, §6).
#include "petmoco/model/enc_channel.hpp"

#include <algorithm>
#include <string>

#include "petmoco/error.hpp"

namespace petmoco::model {
namespace {

std::uint32_t histMask(int len, const char* name) {
  if (len < 1 || len > 32) {
    throw ConfigError(std::string("EncChannelParams.") + name + " = " + std::to_string(len) +
                      ": the debounce length must be 1..32");
  }
  return len == 32 ? 0xFFFFFFFFu : ((1u << len) - 1u);
}

}  // namespace

EncChannel::EncChannel(const EncChannelParams& params)
    : params_(params),
      hist_mask_(histMask(params.debounce_len, "debounce_len")),
      index_hist_mask_(histMask(params.index_debounce_len, "index_debounce_len")),
      arm_cycles_(std::max(params.debounce_len, params.index_debounce_len) + 4) {}

std::uint32_t EncChannel::period() const {
  const QtrEntry* q = state_.q;
  const std::uint32_t sum = q[0].val + q[1].val + q[2].val + q[3].val;  // < 2^28
  const bool any_ovf = q[0].ovf || q[1].ovf || q[2].ovf || q[3].ovf;
  const bool ovf = sum > kMax26 || any_ovf;
  const bool dir = q[0].dir;
  // q5's direction counts too: a reversal at the edge that starts the cycle spoils it.
  const bool dir_change = !(q[0].dir == q[1].dir && q[1].dir == q[2].dir && q[2].dir == q[3].dir &&
                            q[3].dir == q[4].dir);
  const bool err = q[0].err || q[1].err || q[2].err || q[3].err;
  const bool partial = state_.ev_cnt < 5;
  return (static_cast<std::uint32_t>(ovf) << 31) | (static_cast<std::uint32_t>(dir) << 30) |
         (static_cast<std::uint32_t>(dir_change) << 29) | (static_cast<std::uint32_t>(err) << 28) |
         (static_cast<std::uint32_t>(partial) << 27) | std::min(sum, kMax26);
}

std::uint32_t EncChannel::indexLatch() const {
  return (state_.idx_cnt << 28) | (static_cast<std::uint32_t>(state_.latch_dir) << 25) |
         (static_cast<std::uint32_t>(state_.latch_ovf) << 24) | state_.latch_count;
}

std::uint32_t EncChannel::indexStatus() const {
  const EncChannelState& s = state_;
  return (s.err_cnt << 16) | (static_cast<std::uint32_t>(s.err_flag) << 15) |
         (static_cast<std::uint32_t>(s.homed) << 9) |
         (static_cast<std::uint32_t>(s.home_armed) << 8) |
         (static_cast<std::uint32_t>(s.fi.filt) << 7) |
         (static_cast<std::uint32_t>(s.fb.filt) << 6) |
         (static_cast<std::uint32_t>(s.fa.filt) << 5) |
         (static_cast<std::uint32_t>(s.idx_valid) << 4) | s.idx_cnt;
}

std::uint32_t EncChannel::reg(int offset) const {
  switch (offset) {
    case 4:
      return encLoad();
    case 5:
      return encData();
    case 6:
      return period();
    case 7:
      return qtr1();
    case 9:
      return qtr5();
    case 10:
      return run();
    case 11:
      return indexLatch();
    case 12:
      return indexStatus();
    default:
      return 0;
  }
}

}  // namespace petmoco::model
