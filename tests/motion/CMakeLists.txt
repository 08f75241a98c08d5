# SPDX-License-Identifier: MIT
# Tests for motion (readers, head pose, trajectory files, and the petmoco-headmotion tool).
add_executable(petmoco_test_motion readers_test.cpp head_pose_test.cpp trajectory_test.cpp)
target_link_libraries(petmoco_test_motion PRIVATE petmoco::host GTest::gtest_main petmoco::options)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/output)
set(_headmotion_tool "")
if(TARGET petmoco-headmotion)
  set(_headmotion_tool $<TARGET_FILE:petmoco-headmotion>)
  add_dependencies(petmoco_test_motion petmoco-headmotion)
endif()
target_compile_definitions(petmoco_test_motion PRIVATE
  PETMOCO_SHARED_DATA_DIR="${PETMOCO_SHARED_DATA_DIR}"
  PETMOCO_TEST_DATA_DIR="${PETMOCO_TEST_DATA_DIR}"
  PETMOCO_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output"
  PETMOCO_HEADMOTION_TOOL="${_headmotion_tool}"
  PETMOCO_REPO_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(petmoco_test_motion PROPERTIES LABELS motion)
