# SPDX-License-Identifier: MIT
# Benchmarks for control/rt: encoder-interface cycle, UR5 loop step, latest-value exchange, and the
# real 1 kHz loop's period jitter. Run: build/bench/control/petmoco_bench_control
add_executable(petmoco_bench_control bench_control.cpp)
target_link_libraries(petmoco_bench_control PRIVATE petmoco::host benchmark::benchmark
                      petmoco::options)
