// SPDX-License-Identifier: MIT
// The reference-model firmware as a BoardStepper: the frame-level board core with the
// cycle-accurate encoder bank, advanced in closed form over the cycles where nothing but the RUN
// counters can change.
#pragma once

#include <array>
#include <cstdint>
#include <deque>

#include "petmoco/cosim/board_stepper.hpp"
#include "petmoco/m25p16/m25p16.hpp"
#include "petmoco/model/board_core.hpp"
#include "petmoco/model/enc_bank.hpp"
#include "petmoco/model/prom_if.hpp"

namespace petmoco::cosim {

/// petmoco::model::BoardCore with petmoco::model::EncBank. Timing is frame level (docs/board.md
/// section 8): a frame of n bytes takes n cycles in, is decided in the cycle after its last byte
/// (the bank in that cycle's state; the snapshot strobe and channel writes go on the edges from
/// the decision edge), and its reply starts kTurnaround cycles after the decision and takes one
/// cycle per byte. That is not the RTL's internal timing; only the decision-cycle rules are exact.
///
/// Skipping: the lines hold until plant::LineSource::holdUntil; over such a stretch each channel is
/// evaluated edge by edge only until it has settled at its lines (synchronizer and filter, about
/// 14 cycles after a change of its lines), and after that its edges change nothing but RUN, which
/// is advanced in closed form (model::EncBank::stepConstant). The result is identical to stepping
/// every cycle (tests/cosim: every register at every read, on random stimulus).
///
/// The PROM interface (model::PromIf, cycle-accurate) takes the frame's PROM writes one edge each
/// from the decision edge, and runs edge by edge, with the M25P16 flash model on its pins, while a
/// transaction is in progress; idle, it changes nothing and is skipped with the bank.
class ModelBoard final : public BoardStepper {
 public:
  static constexpr std::uint64_t kTurnaround = 16;

  /// `prom_timing`: the flash's (the datasheet's typical program/erase times by default);
  /// `board`: the interface board the firmware is built for (the core model's and the bank's
  /// channel count, DIGIN's layout). @throws ConfigError if board_id is not 0..15.
  ModelBoard(int board_id, plant::LineSource& lines, m25p16::Timing prom_timing = {},
             InterfaceBoard board = InterfaceBoard::kEightChannel);

  const char* name() const noexcept override { return "model"; }
  InterfaceBoard interfaceBoard() const noexcept override { return core_.interfaceBoard(); }
  void setSwitches(std::uint16_t switches) override { switches_ = switches & model::kSwitchMask; }
  std::uint64_t cycle() const noexcept override { return cycle_; }
  void advanceTo(std::uint64_t target) override;
  using BoardStepper::exchange;
  bool exchange(const std::uint8_t* frame, std::size_t len,
                std::vector<CoreFrame>& replies) override;

  /// Skipping on (default) or off (every cycle stepped; for the equivalence test).
  void setSkipping(bool on) noexcept { skipping_ = on; }
  /// Channel-cycles evaluated one edge at a time (model::EncBank::evaluatedChannelCycles); the
  /// rest of the channels x cycle() channel-cycles were taken in closed form.
  std::uint64_t evaluatedChannelCycles() const noexcept { return bank_.evaluatedChannelCycles(); }

  const model::BoardCore& core() const noexcept { return core_; }
  const model::EncBank& bank() const noexcept { return bank_; }
  /// The configuration flash on the PROM interface's pins (erased at construction).
  m25p16::M25p16& prom() noexcept { return flash_; }

 private:
  void step(const plant::Lines& l, bool snap = false, const model::EncWrite* write = nullptr);
  bool promBusy() const noexcept { return !prom_pending_.empty() || !prom_.idle(); }

  model::BoardCore core_;
  model::EncBank bank_;
  plant::LineSource* lines_;
  std::uint64_t cycle_ = 0;
  std::uint16_t switches_ = 0;           // the QLA's switch lines (model::kSwitchMask)
  std::array<std::uint32_t, 2> sync_{};  // raw DIGIN one and two cycles ago (its synchronizer)
  bool skipping_ = true;
  model::PromIf prom_;
  std::deque<model::PromWrite> prom_pending_;
  m25p16::M25p16 flash_;
  bool miso_ = true;  ///< not driven by the flash while it is deselected (pulled up)
};

}  // namespace petmoco::cosim
