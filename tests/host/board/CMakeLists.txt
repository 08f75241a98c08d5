# SPDX-License-Identifier: MIT
# petmoco::board: the feedback and edge-timing velocity decode on hand-built values, the Board API
# over the in-process transport to the board-core model (and to the Verilated core when it is
# built), and end to end against a petmoco-vboard child process (both backends) and petmoco-regs.
# SERIAL: the end-to-end tests run petmoco-vboard children paced to wall time.
set(sources encoder_velocity_test.cpp feedback_decode_test.cpp board_model_test.cpp
            board_e2e_test.cpp mcs_test.cpp prom_model_test.cpp)
set(libs petmoco::host petmoco::sim_cosim)
set(definitions "")
if(PETMOCO_BUILD_RTL_SIM)
  list(APPEND sources board_rtl_test.cpp prom_rtl_test.cpp)  # sim_cosim carries the Verilated core then
endif()
if(TARGET petmoco-vboard)
  list(APPEND definitions PETMOCO_VBOARD_EXE="$<TARGET_FILE:petmoco-vboard>")
endif()
if(TARGET petmoco-regs)
  list(APPEND definitions PETMOCO_REGS_EXE="$<TARGET_FILE:petmoco-regs>")
endif()
petmoco_add_test(petmoco_test_host_board SOURCES ${sources} LIBS ${libs}
                 DEFINITIONS ${definitions} SERIAL)
foreach(tool IN ITEMS petmoco-vboard petmoco-regs)
  if(TARGET ${tool})
    add_dependencies(petmoco_test_host_board ${tool})
  endif()
endforeach()
