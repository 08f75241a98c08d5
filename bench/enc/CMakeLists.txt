# SPDX-License-Identifier: MIT
# Verilated encoder firmware speed, in simulated sysclk cycles per second.
add_executable(petmoco_bench_enc enc_rtl_bench.cpp)
target_link_libraries(petmoco_bench_enc PRIVATE petmoco_rtl_enc_bank petmoco_rtl_enc_channel
                      petmoco::sim_model petmoco::sim_plant benchmark::benchmark petmoco::options)
