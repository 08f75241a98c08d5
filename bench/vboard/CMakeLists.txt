# SPDX-License-Identifier: MIT
# petmoco-vboard round trips and real-time factor over loopback UDP.
# (Added from tools/vboard/CMakeLists.txt until bench/CMakeLists.txt adds it: the guard makes the
# second inclusion a no-op.)
if(TARGET petmoco_bench_vboard OR NOT TARGET petmoco_vboard)
  return()
endif()
add_executable(petmoco_bench_vboard vboard_bench.cpp)
target_link_libraries(petmoco_bench_vboard PRIVATE petmoco_vboard petmoco::host petmoco::sim_net benchmark::benchmark
                      petmoco::options)
