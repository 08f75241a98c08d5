# SPDX-License-Identifier: MIT
# Benchmarks for model: reference-model speed in simulated sysclk cycles per second.
add_executable(petmoco_bench_model bench_model.cpp)
target_link_libraries(petmoco_bench_model PRIVATE
  petmoco::sim_model petmoco::sim_plant benchmark::benchmark petmoco::options)
