# SPDX-License-Identifier: MIT
# The Verilated FPGA1394 board top, one model for every test. Built with SimTiming = 1: its input
# eth_short_timing_i then selects the chip's reference reset and wait times (10 ms + 42.7 ms, 2.6
# million cycles to an initialized board; the board's, SimTiming = 0) or short ones (2000 + 3000
# cycles), so that tests reach an initialized board in thousands of cycles and one test measures
# the reference timing.
# The model is fpga1394_board: fpga1394_top without its SD pads, because Verilator 5.006 does not
# take an outside value on a top-level inout (the BFM drives sd_i and sees sd_o/sd_oe).
petmoco_verilate(TARGET petmoco_rtl_board_top TOP fpga1394_board
                 FILELIST ${PROJECT_SOURCE_DIR}/rtl/board.f ARGS -GSimTiming=1)
target_link_libraries(petmoco_rtl_board_top PUBLIC petmoco_rtl_harness)
