# SPDX-License-Identifier: MIT
# petmoco::kin: poses, the string platform, forward kinematics, calibration, no allocation per
# call. Files written by the tests go to the build tree.
petmoco_add_test(petmoco_test_host_kin
  SOURCES pose_test.cpp string_platform_test.cpp forward_kinematics_test.cpp calibration_test.cpp
          allocation_test.cpp geometry_validation_test.cpp
  LIBS petmoco::host
  DEFINITIONS PETMOCO_KIN_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
