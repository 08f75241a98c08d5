// SPDX-License-Identifier: MIT
// Quiet-cycle skipping (docs/rtl.md, "Skipping quiet cycles"): runs a Verilated top that has the
// skip_i / settled_o / quiet_o ports (enc_bank, board_core) for a number of edges with its inputs
// held, evaluating once for many edges while the top reports settled.
#pragma once

#include <algorithm>
#include <cstdint>
#include <type_traits>

#include "petmoco/rtl/rtl_sim.hpp"

namespace petmoco::rtl {

/// Runs `n` edges of `sim` with the top's inputs held as they are now. `same_as_last_edge` says
/// that these inputs are those of the edge before (a changed input must be seen by one edge of
/// its own before any merging). Every input must stay unchanged over the n edges, with no write,
/// no snapshot and no frame offered; the top's skip_i is left at 0. Returns the evaluations made.
template <class Top>
std::uint64_t runHeld(RtlSim<Top>& sim, std::uint64_t n, bool same_as_last_edge) {
  auto& t = sim.top();
  std::uint64_t evals = 0;
  while (n > 0) {
    std::uint64_t extra = 0;
    if (same_as_last_edge && t.settled_o) {
      extra = std::min<std::uint64_t>(n - 1, t.quiet_o);
    }
    t.skip_i = static_cast<std::remove_reference_t<decltype(t.skip_i)>>(extra);
    sim.tickMerged(extra);
    t.skip_i = 0;
    n -= extra + 1;
    ++evals;
    same_as_last_edge = true;
  }
  return evals;
}

}  // namespace petmoco::rtl
