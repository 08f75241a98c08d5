# SPDX-License-Identifier: MIT
# Tests for control: one GoogleTest executable, label control. The board adapter is tested over
# the in-process board-core model when sim/cosim is in the build.
add_executable(petmoco_test_control
  compensation_test.cpp
  head_replay_test.cpp
  safety_test.cpp
  adapters_test.cpp)
target_link_libraries(petmoco_test_control PRIVATE petmoco::host GTest::gtest_main petmoco::options)
if(TARGET petmoco_sim_cosim)
  target_link_libraries(petmoco_test_control PRIVATE petmoco::sim_cosim)
  target_compile_definitions(petmoco_test_control PRIVATE PETMOCO_CONTROL_HAVE_COSIM)
endif()
gtest_discover_tests(petmoco_test_control PROPERTIES LABELS control)
