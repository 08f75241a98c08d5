// SPDX-License-Identifier: MIT
// The Verilated board core of the QLA build (petmoco_rtl_board_core_qla: 4 channels, "QLA1",
// the QLA switches on sw_i) in its driver.
#pragma once

#include "Vboard_core_qla.h"
#include "Vboard_core_qla___024root.h"
#include "petmoco/rtl/basic_board_core_sim.hpp"

namespace petmoco::rtl {

using BoardCoreQlaSim = BasicBoardCoreSim<Vboard_core_qla>;

}  // namespace petmoco::rtl
