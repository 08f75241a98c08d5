# SPDX-License-Identifier: MIT
# Pin-level bus-functional model of the KSZ8851-16MLL Ethernet controller (board-top tests).
add_library(petmoco_sim_ksz8851 STATIC src/ksz8851_bfm.cpp)
add_library(petmoco::sim_ksz8851 ALIAS petmoco_sim_ksz8851)
target_include_directories(petmoco_sim_ksz8851 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(petmoco_sim_ksz8851 PUBLIC cxx_std_17)
target_link_libraries(petmoco_sim_ksz8851 PUBLIC petmoco_host PRIVATE petmoco_options)
