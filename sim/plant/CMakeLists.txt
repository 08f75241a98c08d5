# SPDX-License-Identifier: MIT
# Plant: string encoders (quadrature A/B/I from string length), later robots, cameras, lasers.
add_library(petmoco_sim_plant INTERFACE)
add_library(petmoco::sim_plant ALIAS petmoco_sim_plant)
target_include_directories(petmoco_sim_plant INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(petmoco_sim_plant INTERFACE petmoco_host)
