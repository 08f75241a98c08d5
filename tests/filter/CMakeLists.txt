# SPDX-License-Identifier: MIT
# Tests for filter.
add_executable(petmoco_test_filter savgol_test.cpp moving_average_test.cpp no_allocation_test.cpp)
target_link_libraries(petmoco_test_filter PRIVATE petmoco::host GTest::gtest_main petmoco::options)
target_compile_definitions(petmoco_test_filter PRIVATE
  PETMOCO_SHARED_DATA_DIR="${PETMOCO_SHARED_DATA_DIR}"
  PETMOCO_TEST_DATA_DIR="${PETMOCO_TEST_DATA_DIR}")
gtest_discover_tests(petmoco_test_filter PROPERTIES LABELS filter)
