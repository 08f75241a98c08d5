# SPDX-License-Identifier: MIT
# Tests for model: directed tests of the reference model and of the host velocity decode.
add_executable(petmoco_test_model
  enc_channel_test.cpp
  enc_bank_test.cpp
  encoder_velocity_test.cpp
  velocity_vs_truth_test.cpp)
target_link_libraries(petmoco_test_model PRIVATE
  petmoco::sim_model petmoco::sim_plant petmoco::host GTest::gtest_main petmoco::options)
gtest_discover_tests(petmoco_test_model PROPERTIES LABELS model)
