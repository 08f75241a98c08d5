// SPDX-License-Identifier: MIT
// The board stepper factory: the reference model, or the Verilated RTL when it is built.
#include "petmoco/cosim/board_stepper.hpp"

#include "petmoco/cosim/model_board.hpp"
#include "petmoco/error.hpp"
#ifdef PETMOCO_HAVE_RTL_SIM
#include "petmoco/cosim/rtl_board.hpp"
#endif

namespace petmoco::cosim {

const char* firmwareName(Firmware firmware) noexcept {
  return firmware == Firmware::kRtl ? "rtl" : "model";
}

bool parseFirmware(const std::string& text, Firmware& out) noexcept {
  if (text == "model" || text == "ref") {
    out = Firmware::kModel;
    return true;
  }
  if (text == "rtl") {
    out = Firmware::kRtl;
    return true;
  }
  return false;
}

bool rtlAvailable() noexcept {
#ifdef PETMOCO_HAVE_RTL_SIM
  return true;
#else
  return false;
#endif
}

std::unique_ptr<BoardStepper> makeBoardStepper(Firmware firmware, int board_id,
                                               plant::LineSource& lines, std::uint32_t seed,
                                               InterfaceBoard board) {
  if (board_id < 0 || board_id > 15) throw ConfigError("board id must be 0..15");
  if (firmware == Firmware::kRtl) {
#ifdef PETMOCO_HAVE_RTL_SIM
    if (board == InterfaceBoard::kQla) return std::make_unique<RtlQlaBoard>(board_id, lines, seed);
    return std::make_unique<RtlBoard>(board_id, lines, seed);
#else
    (void)seed;
    throw ConfigError(
        "the RTL firmware is not in this build (configure with PETMOCO_BUILD_RTL_SIM=ON)");
#endif
  }
  return std::make_unique<ModelBoard>(board_id, lines, m25p16::Timing{}, board);
}

}  // namespace petmoco::cosim
