# SPDX-License-Identifier: MIT
# Verilated encoder firmware speed (restructured, frozen copy, reference model), in simulated
# sysclk cycles per second.
add_executable(petmoco_bench_enc enc_rtl_bench.cpp)
target_link_libraries(petmoco_bench_enc PRIVATE petmoco_rtl_enc_bank petmoco_rtl_enc_channel
                      petmoco_rtl_frozen_enc_bank petmoco::sim_model petmoco::sim_plant
                      benchmark::benchmark petmoco::options)
target_include_directories(petmoco_bench_enc PRIVATE ${PROJECT_SOURCE_DIR}/bench)
