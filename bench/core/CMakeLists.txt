# SPDX-License-Identifier: MIT
# Verilated board core speed (restructured, frozen copy; the board stepper with skipping, and the
# model for reference), in simulated sysclk cycles per second.
add_executable(petmoco_bench_core core_rtl_bench.cpp)
target_include_directories(petmoco_bench_core PRIVATE ${PROJECT_SOURCE_DIR}/bench)
target_link_libraries(petmoco_bench_core PRIVATE petmoco_rtl_board_core petmoco_rtl_frozen_board_core
                      petmoco::sim_cosim petmoco::sim_net petmoco::sim_plant petmoco::host
                      benchmark::benchmark petmoco::options)
