# SPDX-License-Identifier: MIT
# The Verilated FPGA1394 board top, with the chip's reset and wait times shortened so that tests
# reach an initialized board in thousands of cycles instead of 2.6 million (the top's defaults,
# 10 ms + 42.7 ms, stay those of the reference firmware; lint and synthesis use them).
# The model is fpga1394_board: fpga1394_top without its SD pads, because Verilator 5.006 does not
# take an outside value on a top-level inout (the BFM drives sd_i and sees sd_o/sd_oe).
petmoco_verilate(TARGET petmoco_rtl_board_top TOP fpga1394_board
                 FILELIST ${PROJECT_SOURCE_DIR}/rtl/board.f
                 ARGS -GEthResetCycles=2000 -GEthWaitCycles=3000)
target_link_libraries(petmoco_rtl_board_top PUBLIC petmoco_rtl_harness)

# The same top with its default (reference) chip timing, for the one test that measures it.
petmoco_verilate(TARGET petmoco_rtl_board_top_reference TOP fpga1394_board
                 FILELIST ${PROJECT_SOURCE_DIR}/rtl/board.f)
target_link_libraries(petmoco_rtl_board_top_reference PUBLIC petmoco_rtl_harness)
