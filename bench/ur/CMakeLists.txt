# SPDX-License-Identifier: MIT
# petmoco_bench_ur: decode per packet (every version), stream framing, command formatting, one
# simulator cycle. Run: build/bench/ur/petmoco_bench_ur
add_executable(petmoco_bench_ur bench_ur.cpp)
target_link_libraries(petmoco_bench_ur PRIVATE petmoco::sim_ursim petmoco::host benchmark::benchmark
                      petmoco::options)
# petmoco_bench_ursim_attack: the stream's p99 gap under each attack of docs/safety.md against a
# no-attack baseline in the same run (the 10 ms goal). Run: build/bench/ur/petmoco_bench_ursim_attack
add_executable(petmoco_bench_ursim_attack attack_bench.cpp)
target_link_libraries(petmoco_bench_ursim_attack PRIVATE petmoco::sim_ursim petmoco::host
                      petmoco::test_support benchmark::benchmark Threads::Threads petmoco::options)
