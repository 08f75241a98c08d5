// SPDX-License-Identifier: MIT
// The one board stepper: the firmware of the FPGA1394 board (the C++ reference model or the
// Verilated RTL) advanced in simulated sysclk cycles, with encoder lines from a plant::LineSource,
// taking whole Ethernet frames and giving back the frames it sends. petmoco-vboard, the lock-step
// co-simulation and the tests all drive the firmware through this interface.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "petmoco/model/interface_board.hpp"
#include "petmoco/plant/lines.hpp"
#include "petmoco/proto/registers.hpp"

namespace petmoco::cosim {

using proto::kSysclkHz;  ///< The board's sysclk (1394 PHY clock).
inline constexpr int kChannels = plant::kNumChannels;

/// A frame the core sent, and the cycle (from the end of reset) of its first byte.
struct CoreFrame {
  std::vector<std::uint8_t> bytes;
  std::uint64_t cycle = 0;
};

/// Which firmware runs behind the stepper.
enum class Firmware : std::uint8_t {
  kModel,  ///< The C++ reference model (sim/model): frame-level core, cycle-accurate encoder bank.
  kRtl,    ///< The Verilated RTL of board_core (needs PETMOCO_BUILD_RTL_SIM).
};
/// "model" / "rtl".
const char* firmwareName(Firmware firmware) noexcept;
/// Parses "model" or "rtl" ("ref" is taken as "model"); false otherwise.
bool parseFirmware(const std::string& text, Firmware& out) noexcept;
/// Whether the Verilated board core is part of this build.
bool rtlAvailable() noexcept;

using model::InterfaceBoard;

/// A board core in simulated time. Cycles count from the end of the core's reset; the lines of
/// every cycle come from the LineSource given at construction, asked in cycle order.
///
/// Timing contract (docs/board.md section 8), identical for both firmwares: a frame passed to
/// exchange() starts at cycle(), one byte per cycle, and is decided in the cycle after its last
/// byte; the real-time snapshot holds the state of that decision cycle. How long the reply takes
/// is firmware-specific, so callers that must see identical results from both schedule their
/// frames at absolute cycles (advanceTo) rather than relative to the end of an exchange.
class BoardStepper {
 public:
  virtual ~BoardStepper() = default;
  virtual const char* name() const noexcept = 0;
  virtual std::uint64_t cycle() const noexcept = 0;
  /// Runs with no frame coming in until cycle() == target (nothing if target <= cycle()).
  virtual void advanceTo(std::uint64_t target) = 0;
  void advance(std::uint64_t n) { advanceTo(cycle() + n); }
  /// Feeds one whole frame (destination MAC to the last payload byte, no FCS) and runs until the
  /// core is idle again; appends the frames it sent. False if the core did not become idle within
  /// a bound (a wedged core: the frame's fate is unknown).
  virtual bool exchange(const std::uint8_t* frame, std::size_t len,
                        std::vector<CoreFrame>& replies) = 0;
  bool exchange(const std::vector<std::uint8_t>& frame, std::vector<CoreFrame>& replies) {
    return exchange(frame.data(), frame.size(), replies);
  }
  /// The interface board the firmware is built for (docs/board_top.md, "Interface board").
  virtual InterfaceBoard interfaceBoard() const noexcept = 0;
  /// The QLA's home and limit switch lines (model::kSwitchMask layout: [3:0] home, [7:4]
  /// positive, [11:8] negative limit), held from the current cycle on; they show in DIGIN of the
  /// QLA build. The 8-channel build has no switch inputs and ignores them.
  virtual void setSwitches(std::uint16_t switches) = 0;
};

/// @throws ConfigError if board_id is not 0..15 or the firmware is not in this build. `lines`
/// must outlive the stepper (the QLA build uses channels 1-4 of them). `seed` randomizes the RTL's
/// power-up register state (the model has none: its state after reset is defined).
std::unique_ptr<BoardStepper> makeBoardStepper(
    Firmware firmware, int board_id, plant::LineSource& lines, std::uint32_t seed = 1,
    InterfaceBoard board = InterfaceBoard::kEightChannel);

}  // namespace petmoco::cosim
