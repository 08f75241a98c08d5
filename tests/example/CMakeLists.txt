# SPDX-License-Identifier: MIT
# The README's example, compiled and checked, so that it stays true.
add_executable(petmoco_test_example readme_example_test.cpp)
target_link_libraries(petmoco_test_example PRIVATE petmoco::sim_model petmoco::sim_plant petmoco::host
                      GTest::gtest_main petmoco::options)
gtest_discover_tests(petmoco_test_example PROPERTIES LABELS example)
