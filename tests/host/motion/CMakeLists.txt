# SPDX-License-Identifier: MIT
# petmoco::motion: readers, head pose, trajectory files, and the petmoco-headmotion tool.
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/output)
set(headmotion_tool "")
if(TARGET petmoco-headmotion)
  set(headmotion_tool $<TARGET_FILE:petmoco-headmotion>)
endif()
petmoco_add_test(petmoco_test_host_motion
  SOURCES readers_test.cpp head_pose_test.cpp trajectory_test.cpp reader_checks_test.cpp
  LIBS petmoco::host
  DEFINITIONS PETMOCO_SHARED_DATA_DIR="${PETMOCO_SHARED_DATA_DIR}"
              PETMOCO_TEST_DATA_DIR="${PETMOCO_TEST_DATA_DIR}"
              PETMOCO_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output"
              PETMOCO_HEADMOTION_TOOL="${headmotion_tool}"
              PETMOCO_REPO_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET petmoco-headmotion)
  add_dependencies(petmoco_test_host_motion petmoco-headmotion)
endif()
