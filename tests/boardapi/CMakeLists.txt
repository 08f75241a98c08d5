# SPDX-License-Identifier: MIT
# petmoco::board: the feedback decode on hand-built blocks, the Board API over the in-process
# transport to the board-core model (and to the Verilated core when it is built), and end to end
# against a petmoco-vboard child process (both backends) and petmoco-regs.
if(NOT TARGET petmoco_sim_cosim)
  # sim/CMakeLists.txt does not add sim/cosim yet; a later add_subdirectory there must come first
  # (then this is skipped).
  add_subdirectory(${PROJECT_SOURCE_DIR}/sim/cosim ${CMAKE_BINARY_DIR}/sim/cosim)
endif()
add_executable(petmoco_test_boardapi
  alloc_counter.cpp feedback_decode_test.cpp board_model_test.cpp board_e2e_test.cpp)
target_link_libraries(petmoco_test_boardapi PRIVATE petmoco::host petmoco::sim_cosim
                      GTest::gtest_main petmoco::options)
target_include_directories(petmoco_test_boardapi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
if(TARGET petmoco_sim_cosim_rtl)
  target_sources(petmoco_test_boardapi PRIVATE board_rtl_test.cpp)
  target_link_libraries(petmoco_test_boardapi PRIVATE petmoco::sim_cosim_rtl)
endif()
if(TARGET petmoco-vboard)
  target_compile_definitions(petmoco_test_boardapi PRIVATE
                             PETMOCO_VBOARD_EXE="$<TARGET_FILE:petmoco-vboard>")
  add_dependencies(petmoco_test_boardapi petmoco-vboard)
endif()
if(TARGET petmoco-regs)
  target_compile_definitions(petmoco_test_boardapi PRIVATE
                             PETMOCO_REGS_EXE="$<TARGET_FILE:petmoco-regs>")
  add_dependencies(petmoco_test_boardapi petmoco-regs)
endif()
# Alone: the end-to-end tests run petmoco-vboard children paced to wall time.
gtest_discover_tests(petmoco_test_boardapi PROPERTIES LABELS boardapi RUN_SERIAL TRUE)
