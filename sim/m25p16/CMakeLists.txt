# SPDX-License-Identifier: MIT
# Pin-level model of the M25P16 SPI configuration flash (PROM interface tests, vboard's PROM).
add_library(petmoco_sim_m25p16 STATIC src/m25p16.cpp)
add_library(petmoco::sim_m25p16 ALIAS petmoco_sim_m25p16)
target_include_directories(petmoco_sim_m25p16 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(petmoco_sim_m25p16 PUBLIC cxx_std_17)
target_link_libraries(petmoco_sim_m25p16 PRIVATE petmoco_options)
