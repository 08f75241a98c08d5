# SPDX-License-Identifier: MIT
# Benchmarks for proto/net: 60-quadlet feedback encode/decode, CRC, reply codec, in-process block
# read, with allocations per call. Run: build/bench/proto/petmoco_bench_proto
add_executable(petmoco_bench_proto bench_proto.cpp)
target_link_libraries(petmoco_bench_proto PRIVATE petmoco::host petmoco::test_support
                      benchmark::benchmark petmoco::options)
