# SPDX-License-Identifier: MIT
# petmoco-vboard end to end over real UDP on loopback (the tool runs as a child process on an
# ephemeral port), and its stimulus.
if(NOT TARGET petmoco-vboard)
  return()
endif()
add_executable(petmoco_test_vboard vboard_test.cpp stimulus_test.cpp)
target_link_libraries(petmoco_test_vboard PRIVATE petmoco_vboard petmoco::host PkgConfig::PCAP
                      GTest::gtest_main petmoco::options)
target_compile_definitions(petmoco_test_vboard PRIVATE
  PETMOCO_VBOARD_EXE="$<TARGET_FILE:petmoco-vboard>"
  PETMOCO_VBOARD_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}")
add_dependencies(petmoco_test_vboard petmoco-vboard)
gtest_discover_tests(petmoco_test_vboard PROPERTIES LABELS vboard RUN_SERIAL TRUE)
