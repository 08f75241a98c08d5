// SPDX-License-Identifier: MIT
// The Verilated board core of the 8-channel build (petmoco_rtl_board_core) in its driver.
#pragma once

#include "Vboard_core.h"
#include "Vboard_core___024root.h"
#include "petmoco/rtl/basic_board_core_sim.hpp"

namespace petmoco::rtl {

using BoardCoreSim = BasicBoardCoreSim<Vboard_core>;

}  // namespace petmoco::rtl
