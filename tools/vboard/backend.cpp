// SPDX-License-Identifier: MIT
// Backends of the virtual board: the Verilated board core (and the C++ model when it is built).
#include "backend.hpp"

#include <algorithm>
#include <array>

#include "petmoco/error.hpp"
#include "petmoco/model/board_core.hpp"
#include "petmoco/model/enc_bank.hpp"
#include "petmoco/rtl/board_core_sim.hpp"

namespace petmoco::vboard {
namespace {

/// Cycles a frame may take before the core counts as wedged (a 1518-byte frame in and out is
/// about 3100 cycles).
constexpr std::uint64_t kExchangeBound = 200000;

class RtlBackend final : public Backend {
 public:
  RtlBackend(int board_id, std::uint32_t seed) : sim_(seed, board_id), cycle0_(sim_.cycle()) {
    // The lines of cycle 0 from the first edge after reset, while the filters fill (the channels
    // arm only after that, so the starting position is not counted).
  }

  const char* name() const override { return "rtl"; }
  std::uint64_t cycle() const override { return sim_.cycle() - cycle0_; }

  void advance(std::uint64_t n, LineDriver& lines) override {
    for (std::uint64_t i = 0; i < n; ++i) step(lines);
  }

  bool exchange(const std::uint8_t* frame, std::size_t len, LineDriver& lines,
                std::vector<CoreFrame>& replies) override {
    sim_.send(std::vector<std::uint8_t>(frame, frame + len));
    bool idle = false;
    for (std::uint64_t i = 0; i < kExchangeBound && !idle; ++i) {
      step(lines);
      idle = sim_.idle();
    }
    auto& out = sim_.replies();
    while (!out.empty()) {
      replies.push_back({std::move(out.front().bytes), out.front().first_beat - cycle0_});
      out.pop_front();
    }
    sim_.taken().clear();
    return idle;
  }

 private:
  void step(LineDriver& lines) {
    std::uint8_t a = 0, b = 0, idx = 0;
    lines.linesAt(sim_.cycle() - cycle0_, a, b, idx);
    auto& t = sim_.top();
    t.enc_a_i = a;
    t.enc_b_i = b;
    t.enc_i_i = idx;
    sim_.tick();
  }

  rtl::BoardCoreSim sim_;
  std::uint64_t cycle0_;
};

/// The C++ frame-level model (petmoco::model::BoardCore) with the cycle-accurate encoder-bank
/// model stepped every cycle. Timing is frame level (docs/board.md section 8): a frame of n bytes
/// takes n cycles in, is decided in the cycle after its last byte (the bank in that cycle's
/// state), and its reply starts kTurnaround cycles after the decision and takes one cycle per byte;
/// that is not the RTL's internal timing (only the decision-cycle rules are exact).
class ModelBackend final : public Backend {
 public:
  static constexpr std::uint64_t kTurnaround = 16;

  ModelBackend(int board_id) : core_(board_id), bank_(kChannels) {
    model::EncBankInputs in;
    in.rst = true;
    bank_.step(in);  // reset; cycle 0 is the first cycle after it
  }

  const char* name() const override { return "ref"; }
  std::uint64_t cycle() const override { return cycle_; }

  void advance(std::uint64_t n, LineDriver& lines) override {
    for (std::uint64_t i = 0; i < n; ++i) step(lines);
  }

  bool exchange(const std::uint8_t* frame, std::size_t len, LineDriver& lines,
                std::vector<CoreFrame>& replies) override {
    const std::uint64_t first = cycle_;
    for (std::size_t i = 0; i < len; ++i) step(lines);  // one byte per edge
    model::CoreContext ctx;
    ctx.decision_cycle = cycle_;
    ctx.rx_time = static_cast<std::uint16_t>(std::min<std::size_t>(len - 1, 0xFFFF));
    ctx.enc = &bank_;
    // DIGIN: the raw lines through the two-flop synchronizer ([31:24] A, [23:16] B, [15:8] I).
    ctx.digin = static_cast<std::uint32_t>(hist_a_[1]) << 24 |
                static_cast<std::uint32_t>(hist_b_[1]) << 16 |
                static_cast<std::uint32_t>(hist_i_[1]) << 8;
    auto res = core_.process(frame, len, false, ctx);
    // The decision edge: snapshot strobe and the channel writes (one edge each).
    step(lines, res.rt_snapshot, res.enc_writes.empty() ? nullptr : &res.enc_writes[0]);
    for (std::size_t k = 1; k < res.enc_writes.size(); ++k) step(lines, false, &res.enc_writes[k]);
    if (res.replied) {
      const std::uint64_t start = ctx.decision_cycle + kTurnaround;
      while (cycle_ < start) step(lines);
      if (res.reply_total_time_offset >= 0) {
        const auto total =
            static_cast<std::uint16_t>(std::min<std::uint64_t>(start - first, 0xFFFF));
        res.reply[static_cast<std::size_t>(res.reply_total_time_offset)] =
            static_cast<std::uint8_t>(total >> 8);
        res.reply[static_cast<std::size_t>(res.reply_total_time_offset) + 1] =
            static_cast<std::uint8_t>(total);
      }
      for (std::size_t i = 0; i < res.reply.size(); ++i) step(lines);
      replies.push_back({std::move(res.reply), start});
    }
    return true;
  }

 private:
  void step(LineDriver& lines, bool snap = false, const model::EncWrite* write = nullptr) {
    std::uint8_t a = 0, b = 0, idx = 0;
    lines.linesAt(cycle_, a, b, idx);
    model::EncBankInputs in;
    in.a = a;
    in.b = b;
    in.index = idx;
    in.snap = snap;
    if (write != nullptr) {
      in.reg_wen = true;
      in.reg_waddr = write->addr;
      in.reg_wdata = write->data;
    }
    bank_.step(in);
    hist_a_[1] = hist_a_[0];
    hist_b_[1] = hist_b_[0];
    hist_i_[1] = hist_i_[0];
    hist_a_[0] = a;
    hist_b_[0] = b;
    hist_i_[0] = idx;
    ++cycle_;
  }

  model::BoardCore core_;
  model::EncBank bank_;
  std::uint64_t cycle_ = 0;
  std::array<std::uint8_t, 2> hist_a_{}, hist_b_{}, hist_i_{};
};

}  // namespace

bool modelAvailable() noexcept { return true; }

std::unique_ptr<Backend> makeBackend(BackendKind kind, int board_id, std::uint32_t seed) {
  if (board_id < 0 || board_id > 15) throw ConfigError("board id must be 0..15");
  switch (kind) {
    case BackendKind::kRtl:
      return std::make_unique<RtlBackend>(board_id, seed);
    case BackendKind::kModel:
      return std::make_unique<ModelBackend>(board_id);
  }
  throw ConfigError("unknown backend");
}

}  // namespace petmoco::vboard
