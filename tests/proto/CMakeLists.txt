# SPDX-License-Identifier: MIT
# Tests for proto: golden datagrams, round trips, malformed input, block layouts.
add_executable(petmoco_test_proto test_packet.cpp test_rt_block.cpp)
target_link_libraries(petmoco_test_proto PRIVATE petmoco::host GTest::gtest_main petmoco::options)
gtest_discover_tests(petmoco_test_proto PROPERTIES LABELS proto)
