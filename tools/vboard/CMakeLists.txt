# SPDX-License-Identifier: MIT
# petmoco-vboard: the virtual FPGA1394 board (Verilated board core or C++ model) on UDP.
include(GNUInstallDirs)
add_library(petmoco_vboard STATIC vboard.cpp stimulus.cpp robot_lines.cpp robot_motion.cpp)
add_library(petmoco::vboard ALIAS petmoco_vboard)
target_include_directories(petmoco_vboard PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(petmoco_vboard
  PUBLIC petmoco::host petmoco::sim_plant petmoco::sim_cosim Threads::Threads
  PRIVATE petmoco::sim_net PkgConfig::PCAP petmoco::options)

add_executable(petmoco-vboard main.cpp)
target_link_libraries(petmoco-vboard PRIVATE petmoco_vboard petmoco::tool_common CLI11::CLI11
                      petmoco::options)
install(TARGETS petmoco-vboard RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
