# SPDX-License-Identifier: MIT
# petmoco_bench_ur: decode per packet (every version), stream framing, command formatting, one
# simulator cycle. Run: build/bench/ur/petmoco_bench_ur
add_executable(petmoco_bench_ur bench_ur.cpp)
target_link_libraries(petmoco_bench_ur PRIVATE petmoco::sim_ursim petmoco::host benchmark::benchmark
                      petmoco::options)
