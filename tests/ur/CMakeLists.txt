# SPDX-License-Identifier: MIT
# petmoco::ur: packet codec against reference-built packets, framing, commands, the socket client.
add_executable(petmoco_test_ur rt_packet_test.cpp framer_test.cpp command_test.cpp
                               rt_client_test.cpp no_allocation_test.cpp)
target_link_libraries(petmoco_test_ur PRIVATE petmoco::host GTest::gtest_main petmoco::options)
gtest_discover_tests(petmoco_test_ur PROPERTIES LABELS ur)
