# SPDX-License-Identifier: MIT
# The FPGA1394 board top through its KSZ8851 pins: the Verilated top (short chip reset, see
# sim/verilator/board) against the KSZ8851 bus-functional model; lint and synthesis of the top.
petmoco_add_rtl_test(NAME petmoco_test_board
  SOURCES board_init_test.cpp board_protocol_test.cpp ksz8851_bfm_test.cpp
  LIBS petmoco_rtl_board_top petmoco::sim_ksz8851 petmoco::host
  LABELS board)

petmoco_add_rtl_lint(NAME rtl_lint_board TOP fpga1394_top FILELIST ${PROJECT_SOURCE_DIR}/rtl/board.f)
petmoco_add_rtl_synth(NAME rtl_synth_board TOP fpga1394_top FILELIST ${PROJECT_SOURCE_DIR}/rtl/board.f
                      ARGS --lut-budget 6822)
