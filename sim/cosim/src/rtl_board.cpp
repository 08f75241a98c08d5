// SPDX-License-Identifier: MIT
// The Verilated board core as a BoardStepper.
#include "petmoco/cosim/rtl_board.hpp"

#include <algorithm>
#include <type_traits>
#include <utility>

#include "petmoco/error.hpp"

namespace petmoco::cosim {
namespace {

int checkedId(int board_id) {
  if (board_id < 0 || board_id > 15) throw ConfigError("board id must be 0..15");
  return board_id;
}

}  // namespace

template <class Sim>
BasicRtlBoard<Sim>::BasicRtlBoard(int board_id, plant::LineSource& lines, std::uint32_t seed,
                                  m25p16::Timing prom_timing)
    : sim_(seed, checkedId(board_id)), prom_(prom_timing), lines_(&lines), cycle0_(sim_.cycle()) {
  sim_.top().prom_miso_i = 1;  // not driven by the flash while it is deselected (pulled up)
}

template <class Sim>
void BasicRtlBoard<Sim>::tick() {
  sim_.tick();
  auto& t = sim_.top();
  const bool cs_n = t.prom_cs_n_o != 0, sclk = t.prom_sclk_o != 0, mosi = t.prom_mosi_o != 0;
  if (cs_n != prom_cs_n_ || sclk != prom_sclk_ || mosi != prom_mosi_) {
    prom_cs_n_ = cs_n;
    prom_sclk_ = sclk;
    prom_mosi_ = mosi;
    // Picoseconds at 49.152 MHz (20 345 ps per cycle).
    const std::uint64_t t_ps = sim_.cycle() * 20345u;
    t.prom_miso_i = prom_.step(t_ps, cs_n, sclk, mosi) ? 1 : 0;
  }
}

template <class Sim>
void BasicRtlBoard<Sim>::drive(const plant::Lines& l) {
  auto& t = sim_.top();
  t.enc_a_i = l.a;
  t.enc_b_i = l.b;
  t.enc_i_i = l.index;
}

template <class Sim>
void BasicRtlBoard<Sim>::runConstant(const plant::Lines& l, std::uint64_t n) {
  drive(l);
  // The PROM's SPI transfers run cycle by cycle with the flash on the pins; once the PROM
  // interface is idle (and nothing else is in flight), the core reports settled and the rest of
  // the stretch runs with quiet-cycle skipping (the pins do not move while it is idle).
  auto& t = sim_.top();
  while (n > 0 && !t.settled_o) {
    tick();
    --n;
  }
  if (n > 0) sim_.runQuiet(n);
}

template <class Sim>
void BasicRtlBoard<Sim>::advanceTo(std::uint64_t target) {
  while (cycle() < target) {
    const std::uint64_t now = cycle();
    const plant::Lines l = lines_->linesAt(now);
    const std::uint64_t end = std::min(target, std::max(lines_->holdUntil(now), now + 1));
    runConstant(l, end - now);
  }
}

template <class Sim>
bool BasicRtlBoard<Sim>::exchange(const std::uint8_t* frame, std::size_t len,
                                  std::vector<CoreFrame>& replies) {
  sim_.send(std::vector<std::uint8_t>(frame, frame + len));
  bool idle = false;
  std::uint64_t hold_end = cycle();  // the lines driven hold before this cycle
  for (std::uint64_t i = 0; i < kExchangeBound && !idle; ++i) {
    const std::uint64_t now = cycle();
    if (now >= hold_end) {  // look the lines up only where they may change
      drive(lines_->linesAt(now));
      hold_end = std::max(lines_->holdUntil(now), now + 1);
    }
    tick();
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

template <class Sim>
InterfaceBoard BasicRtlBoard<Sim>::interfaceBoard() const noexcept {
  return std::is_same_v<Sim, rtl::BoardCoreQlaSim> ? InterfaceBoard::kQla
                                                   : InterfaceBoard::kEightChannel;
}

template <class Sim>
void BasicRtlBoard<Sim>::setSwitches(std::uint16_t switches) {
  sim_.top().sw_i = static_cast<SData>(switches & model::kSwitchMask);
}

template class BasicRtlBoard<rtl::BoardCoreSim>;
template class BasicRtlBoard<rtl::BoardCoreQlaSim>;

}  // namespace petmoco::cosim
