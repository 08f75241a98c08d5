// SPDX-License-Identifier: MIT
// The PROM round trip (prom_round_trip.hpp) through the reference model: cosim::ModelBoard's
// model::PromIf with the M25P16 model on its pins, for the 8-channel and the QLA build.
#include "petmoco/cosim/model_board.hpp"
#include "petmoco/plant/lines.hpp"
#include "prom_round_trip.hpp"

namespace petmoco::test {
namespace {

TEST(PromOverModel, StockSequenceProgramsVerifiesAndReadsBackAnImage) {
  plant::FunctionLines lines([](int, std::uint64_t) { return std::int64_t{0}; }, 3000);
  cosim::ModelBoard core(2, lines, fastFlash());
  programVerifyReadBack(core, core.prom());
}

TEST(PromOverModel, StockSequenceProgramsVerifiesAndReadsBackAnImageOnTheQlaBuild) {
  plant::FunctionLines lines([](int, std::uint64_t) { return std::int64_t{0}; }, 3000);
  cosim::ModelBoard core(2, lines, fastFlash(), cosim::InterfaceBoard::kQla);
  programVerifyReadBack(core, core.prom());
}

}  // namespace
}  // namespace petmoco::test
