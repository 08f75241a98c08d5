# SPDX-License-Identifier: MIT
# In-process co-simulation: a net::Transport to a simulated board core (model, or RTL when it is
# built), no sockets.
add_library(petmoco_sim_cosim STATIC src/core_transport.cpp)
add_library(petmoco::sim_cosim ALIAS petmoco_sim_cosim)
target_include_directories(petmoco_sim_cosim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(petmoco_sim_cosim PUBLIC petmoco_host petmoco::sim_model petmoco::sim_net
                      petmoco::sim_plant PRIVATE petmoco_options)
if(PETMOCO_BUILD_RTL_SIM)
  # rtl_core.hpp: the Verilated board core (the target is defined in sim/verilator).
  add_library(petmoco_sim_cosim_rtl INTERFACE)
  add_library(petmoco::sim_cosim_rtl ALIAS petmoco_sim_cosim_rtl)
  target_link_libraries(petmoco_sim_cosim_rtl INTERFACE petmoco_sim_cosim petmoco_rtl_board_core)
endif()
