// SPDX-License-Identifier: MIT
// The Verilated board core as a BoardStepper (needs PETMOCO_BUILD_RTL_SIM; link
// petmoco::sim_cosim, which carries the RTL when it is built).
#pragma once

#include <cstdint>
#include <vector>

#include "petmoco/cosim/board_stepper.hpp"
#include "petmoco/m25p16/m25p16.hpp"
#include "petmoco/rtl/board_core_qla_sim.hpp"
#include "petmoco/rtl/board_core_sim.hpp"

namespace petmoco::cosim {

/// A Verilated board_core in its driver (`Sim`: rtl::BoardCoreSim, the 8-channel build, or
/// rtl::BoardCoreQlaSim, the QLA build) with its encoder inputs driven from the lines and an
/// M25P16 flash model on its PROM pins (docs/prom.md).
/// advanceTo() asks the source how long the lines hold and runs each stretch of constant lines
/// with runConstant(): the place for a harness that can advance quiet cycles in one evaluation.
template <class Sim>
class BasicRtlBoard final : public BoardStepper {
 public:
  /// Cycles a frame may take before the core counts as wedged (a 1518-byte frame in and out is
  /// about 3100 cycles).
  static constexpr std::uint64_t kExchangeBound = 200000;

  /// `seed` randomizes the RTL's power-up register state; `prom_timing` is the flash's (the
  /// datasheet's typical program/erase times by default). @throws ConfigError if board_id is not
  /// 0..15.
  BasicRtlBoard(int board_id, plant::LineSource& lines, std::uint32_t seed = 1,
                m25p16::Timing prom_timing = {});

  const char* name() const noexcept override { return "rtl"; }
  InterfaceBoard interfaceBoard() const noexcept override;
  void setSwitches(std::uint16_t switches) override;
  std::uint64_t cycle() const noexcept override { return sim_.cycle() - cycle0_; }
  void advanceTo(std::uint64_t target) override;
  using BoardStepper::exchange;
  bool exchange(const std::uint8_t* frame, std::size_t len,
                std::vector<CoreFrame>& replies) override;

  Sim& sim() noexcept { return sim_; }
  /// The configuration flash on the core's PROM pins (erased at construction).
  m25p16::M25p16& prom() noexcept { return prom_; }

 private:
  void drive(const plant::Lines& l);
  /// `n` cycles with the lines `l` and no frame in flight.
  void runConstant(const plant::Lines& l, std::uint64_t n);
  /// One core cycle, then the flash sees the PROM pins (when they changed) and drives MISO.
  void tick();

  Sim sim_;
  m25p16::M25p16 prom_;
  bool prom_cs_n_ = true, prom_sclk_ = false, prom_mosi_ = false;
  plant::LineSource* lines_;
  std::uint64_t cycle0_;
};

/// The 8-channel build ("DQLA").
using RtlBoard = BasicRtlBoard<rtl::BoardCoreSim>;
/// The QLA build ("QLA1", 4 channels, the switches on sw_i).
using RtlQlaBoard = BasicRtlBoard<rtl::BoardCoreQlaSim>;

extern template class BasicRtlBoard<rtl::BoardCoreSim>;
extern template class BasicRtlBoard<rtl::BoardCoreQlaSim>;

}  // namespace petmoco::cosim
