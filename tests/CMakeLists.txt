# SPDX-License-Identifier: MIT
# GoogleTest suites, one executable per area (tests/<area>/CMakeLists.txt).
set(PETMOCO_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(PETMOCO_SHARED_DATA_DIR ${PROJECT_SOURCE_DIR}/../shared/data CACHE PATH
    "The shared motion-capture data (tests that need it skip when it is absent)")
add_subdirectory(model)
add_subdirectory(coremodel)
add_subdirectory(kin)
add_subdirectory(filter)
add_subdirectory(motion)
add_subdirectory(proto)
add_subdirectory(net)
add_subdirectory(example)
if(PETMOCO_BUILD_RTL_SIM)
  add_subdirectory(enc)
  add_subdirectory(core)
  add_subdirectory(board)
  add_subdirectory(vboard)
endif()
