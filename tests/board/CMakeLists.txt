# SPDX-License-Identifier: MIT
# The FPGA1394 board top through its KSZ8851 pins: the Verilated top (short chip reset, see
# sim/verilator/board) against the KSZ8851 bus-functional model; lint and synthesis of the top.
# Not petmoco_add_rtl_test: its LABELS "rtl;<area>" reaches gtest_discover_tests as two words, so
# the discovered tests get only the label "rtl" (ctest -L board would find none of them).
add_executable(petmoco_test_board board_init_test.cpp board_protocol_test.cpp ksz8851_bfm_test.cpp)
target_link_libraries(petmoco_test_board PRIVATE petmoco_rtl_board_top petmoco::sim_ksz8851
                      petmoco::host GTest::gtest_main petmoco::options)
gtest_discover_tests(petmoco_test_board DISCOVERY_TIMEOUT 60 PROPERTIES LABELS board)

# The reference timing (2.6 million cycles to init_ok) on the top built with its defaults: its own
# executable, since both Verilated models are classes named Vfpga1394_board.
add_executable(petmoco_test_board_timing board_reference_timing_test.cpp)
target_compile_definitions(petmoco_test_board_timing PRIVATE PETMOCO_BOARD_REFERENCE_TIMING=1)
target_link_libraries(petmoco_test_board_timing PRIVATE petmoco_rtl_board_top_reference
                      petmoco::sim_ksz8851 GTest::gtest_main petmoco::options)
gtest_discover_tests(petmoco_test_board_timing DISCOVERY_TIMEOUT 60 PROPERTIES LABELS board)

petmoco_add_rtl_lint(NAME rtl_lint_board TOP fpga1394_top FILELIST ${PROJECT_SOURCE_DIR}/rtl/board.f)
petmoco_add_rtl_synth(NAME rtl_synth_board TOP fpga1394_top FILELIST ${PROJECT_SOURCE_DIR}/rtl/board.f
                      ARGS --lut-budget 6822)

# The UCF places every pin of the top once (LVCMOS33), and the yosys script reads rtl/board.f.
add_test(NAME board_ucf_matches_top
  COMMAND ${PROJECT_SOURCE_DIR}/constraints/check_ucf.sh ${PROJECT_SOURCE_DIR}/rtl/board/fpga1394_top.v
          ${PROJECT_SOURCE_DIR}/constraints/fpga1394_rev21.ucf)
add_test(NAME board_ys_matches_filelist
  COMMAND bash -c "diff <(grep -v '^//' rtl/board.f | sed '/^$/d') <(sed -n 's|^read_verilog -defer rtl/||p' constraints/synth_board.ys)"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(board_ucf_matches_top board_ys_matches_filelist PROPERTIES LABELS "board;rtl")
