// SPDX-License-Identifier: MIT
// Backends of the virtual board: the Verilated board core (and the C++ model when it is built).
#include "backend.hpp"

#include "petmoco/error.hpp"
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

  std::uint64_t advance(std::uint64_t n, LineDriver& lines,
                        const std::atomic<bool>& interrupt) override {
    std::uint64_t i = 0;
    while (i < n) {
      step(lines);
      ++i;
      if (interrupt.load(std::memory_order_relaxed)) break;
    }
    return i;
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

}  // namespace

bool modelAvailable() noexcept { return false; }

std::unique_ptr<Backend> makeBackend(BackendKind kind, int board_id, std::uint32_t seed) {
  if (board_id < 0 || board_id > 15) throw ConfigError("board id must be 0..15");
  switch (kind) {
    case BackendKind::kRtl:
      return std::make_unique<RtlBackend>(board_id, seed);
    case BackendKind::kModel:
      break;
  }
  throw ConfigError(
      "--model ref: the C++ frame-level board-core model (petmoco::model::BoardCore) is not in "
      "this build yet; use --model rtl");
}

}  // namespace petmoco::vboard
