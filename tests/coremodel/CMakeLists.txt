# SPDX-License-Identifier: MIT
# Tests for coremodel: directed tests of the frame-level board-core model (docs/board.md).
add_executable(petmoco_test_coremodel
  board_core_net_test.cpp
  board_core_1394_test.cpp)
target_link_libraries(petmoco_test_coremodel PRIVATE
  petmoco::sim_model petmoco::host GTest::gtest_main petmoco::options)
gtest_discover_tests(petmoco_test_coremodel PROPERTIES LABELS coremodel)
