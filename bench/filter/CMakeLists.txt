# SPDX-License-Identifier: MIT
# Benchmarks for filter: streaming Savitzky-Golay and moving average per sample, and the batch
# savgolFilter per sample. Run: build/bench/filter/petmoco_bench_filter
add_executable(petmoco_bench_filter bench_filter.cpp)
target_link_libraries(petmoco_bench_filter PRIVATE petmoco::host benchmark::benchmark petmoco::options)
