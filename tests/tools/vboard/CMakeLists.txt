# SPDX-License-Identifier: MIT
# petmoco-vboard end to end over real UDP on loopback (the tool runs as a child process on an
# ephemeral port), its stimulus, and its strings from two robots' streams (--robots). SERIAL: the
# tool is paced to wall time.
if(NOT TARGET petmoco-vboard)
  return()
endif()
petmoco_add_test(petmoco_test_tools_vboard SOURCES vboard_test.cpp stimulus_test.cpp
  robot_lines_test.cpp robot_motion_test.cpp stock_tools_test.cpp
  LIBS petmoco_vboard petmoco::host petmoco::sim_ursim PkgConfig::PCAP
  DEFINITIONS PETMOCO_VBOARD_EXE="$<TARGET_FILE:petmoco-vboard>"
              PETMOCO_VBOARD_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}"
  SERIAL)
add_dependencies(petmoco_test_tools_vboard petmoco-vboard)
