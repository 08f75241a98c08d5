# SPDX-License-Identifier: MIT
# Tests for net: client over in-process and loopback UDP transports, under injected faults; the
# capture tool and the Wireshark dissector on a pcap the tests write.
add_executable(petmoco_test_net test_client.cpp test_faults.cpp test_udp.cpp)
target_link_libraries(petmoco_test_net PRIVATE petmoco::host GTest::gtest_main petmoco::options)

# Capture tests need libpcap (found by the top-level CMake when tools are built).
if(TARGET PkgConfig::PCAP)
  if(NOT TARGET petmoco-capture)
    # Until tools/CMakeLists.txt adds tools/capture itself.
    add_subdirectory(${PROJECT_SOURCE_DIR}/tools/capture ${PROJECT_BINARY_DIR}/tools/capture)
  endif()
  find_program(PETMOCO_TSHARK tshark)
  target_sources(petmoco_test_net PRIVATE test_capture.cpp)
  target_link_libraries(petmoco_test_net PRIVATE PkgConfig::PCAP)
  target_compile_definitions(petmoco_test_net PRIVATE
    PETMOCO_CAPTURE_EXE="$<TARGET_FILE:petmoco-capture>"
    PETMOCO_DISSECTOR="${PROJECT_SOURCE_DIR}/tools/wireshark/petmoco_dvrk.lua"
    PETMOCO_TSHARK="${PETMOCO_TSHARK}"
    PETMOCO_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  add_dependencies(petmoco_test_net petmoco-capture)
endif()
gtest_discover_tests(petmoco_test_net PROPERTIES LABELS net)
