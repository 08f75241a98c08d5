# SPDX-License-Identifier: MIT
# petmoco ursim: kinematics, controller dynamics and safety, in-process connection, the TCP server
# with the socket client, and petmoco-ursim / petmoco-ur end to end (child processes).
add_executable(petmoco_test_ursim kinematics_test.cpp controller_test.cpp server_test.cpp)
target_link_libraries(petmoco_test_ursim PRIVATE petmoco::sim_ursim petmoco::host GTest::gtest_main
                      petmoco::options)
if(TARGET petmoco-ursim AND TARGET petmoco-ur)
  target_compile_definitions(petmoco_test_ursim PRIVATE
    PETMOCO_URSIM_EXE="$<TARGET_FILE:petmoco-ursim>" PETMOCO_UR_EXE="$<TARGET_FILE:petmoco-ur>")
  add_dependencies(petmoco_test_ursim petmoco-ursim petmoco-ur)
endif()
# Alone: loopback TCP at 125 Hz on wall time.
gtest_discover_tests(petmoco_test_ursim PROPERTIES LABELS ursim RUN_SERIAL TRUE)
