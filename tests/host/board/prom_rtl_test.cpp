// SPDX-License-Identifier: MIT
// The PROM round trip (prom_round_trip.hpp) through the RTL: the Verilated board core's prom_if
// (cosim::RtlBoard, the 8-channel build; cosim::RtlQlaBoard, the QLA build) with the M25P16 model
// on its pins.
#include "petmoco/cosim/rtl_board.hpp"
#include "petmoco/plant/lines.hpp"
#include "prom_round_trip.hpp"

namespace petmoco::test {
namespace {

TEST(PromOverRtl, StockSequenceProgramsVerifiesAndReadsBackAnImage) {
  plant::FunctionLines lines([](int, std::uint64_t) { return std::int64_t{0}; }, 3000);
  cosim::RtlBoard core(2, lines, 1, fastFlash());
  programVerifyReadBack(core, core.prom());
}

TEST(PromOverRtl, StockSequenceProgramsVerifiesAndReadsBackAnImageOnTheQlaBuild) {
  plant::FunctionLines lines([](int, std::uint64_t) { return std::int64_t{0}; }, 3000);
  cosim::RtlQlaBoard core(2, lines, 1, fastFlash());
  programVerifyReadBack(core, core.prom());
}

}  // namespace
}  // namespace petmoco::test
