# SPDX-License-Identifier: MIT
# petmoco_bench_cosim: simulated seconds per wall-clock second of the coarse experiment's lab (the
# whole system in lock step) with the model and the RTL firmware, with and without the logs.
add_executable(petmoco_bench_cosim bench_cosim.cpp)
target_link_libraries(petmoco_bench_cosim PRIVATE petmoco::sim_cosim petmoco::host
                      benchmark::benchmark petmoco::options)
target_compile_definitions(petmoco_bench_cosim PRIVATE
  PETMOCO_BENCH_OUT="${CMAKE_CURRENT_BINARY_DIR}")
