# SPDX-License-Identifier: MIT
# Tests for rt: one GoogleTest executable, label rt. allocation_test.cpp replaces the global
# operator new of this executable to count allocations.
add_executable(petmoco_test_rt
  clock_test.cpp
  loop_stats_test.cpp
  latest_value_test.cpp
  encoder_interface_test.cpp
  ur5_loop_test.cpp
  closed_loop_test.cpp
  allocation_test.cpp)
target_link_libraries(petmoco_test_rt PRIVATE petmoco::host GTest::gtest_main petmoco::options)
gtest_discover_tests(petmoco_test_rt PROPERTIES LABELS rt)
