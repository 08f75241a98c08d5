# SPDX-License-Identifier: MIT
# The FPGA1394 board top through its KSZ8851 pins: the Verilated top (short chip reset, see
# sim/verilator/board) against the KSZ8851 bus-functional model; lint and synthesis of the top.
set(board_sources board_init_test.cpp ksz8851_bfm_test.cpp)
# Which core rtl/board.f names: the echo stand-in (tests/board/stand_in) or the portable core.
file(READ ${PROJECT_SOURCE_DIR}/rtl/board.f board_filelist)
if(board_filelist MATCHES "stand_in/board_core.v")
  list(APPEND board_sources board_echo_test.cpp)
else()
  list(APPEND board_sources board_protocol_test.cpp)
endif()
petmoco_add_rtl_test(NAME petmoco_test_board
  SOURCES ${board_sources}
  LIBS petmoco_rtl_board_top petmoco::sim_ksz8851 petmoco::host
  LABELS board)

petmoco_add_rtl_lint(NAME rtl_lint_board TOP fpga1394_top FILELIST ${PROJECT_SOURCE_DIR}/rtl/board.f)
petmoco_add_rtl_synth(NAME rtl_synth_board TOP fpga1394_top FILELIST ${PROJECT_SOURCE_DIR}/rtl/board.f
                      ARGS --lut-budget 6822)
