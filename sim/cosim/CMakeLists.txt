# SPDX-License-Identifier: MIT
# Co-simulation: the board stepper (reference model, or the Verilated RTL when it is built) and an
# in-process net::Transport to it, no sockets.
add_library(petmoco_sim_cosim STATIC src/board_stepper.cpp src/model_board.cpp
                                     src/core_transport.cpp src/lab.cpp src/lab_logger.cpp)
add_library(petmoco::sim_cosim ALIAS petmoco_sim_cosim)
target_include_directories(petmoco_sim_cosim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(petmoco_sim_cosim PUBLIC petmoco_host petmoco::sim_model petmoco::sim_net
                      petmoco::sim_plant petmoco::sim_ursim petmoco::sim_m25p16
                      PRIVATE petmoco_options)
if(PETMOCO_BUILD_RTL_SIM)
  # rtl_board.hpp: the Verilated board cores of both builds (the targets are defined in sim/rtl).
  target_sources(petmoco_sim_cosim PRIVATE src/rtl_board.cpp)
  target_compile_definitions(petmoco_sim_cosim PRIVATE PETMOCO_HAVE_RTL_SIM)
  target_link_libraries(petmoco_sim_cosim PUBLIC petmoco_rtl_board_core petmoco_rtl_board_core_qla)
endif()
