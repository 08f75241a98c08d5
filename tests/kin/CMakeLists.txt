# SPDX-License-Identifier: MIT
# Tests for kin: one GoogleTest executable, label kin.
add_executable(petmoco_test_kin
  pose_test.cpp
  string_platform_test.cpp
  forward_kinematics_test.cpp
  calibration_test.cpp
  allocation_test.cpp)
target_link_libraries(petmoco_test_kin PRIVATE petmoco::host GTest::gtest_main petmoco::options)
# Files written by the tests go to the build tree.
target_compile_definitions(petmoco_test_kin PRIVATE
  PETMOCO_KIN_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
gtest_discover_tests(petmoco_test_kin PROPERTIES LABELS kin)
