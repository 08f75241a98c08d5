# SPDX-License-Identifier: MIT
# petmoco/data_files.hpp: where the shipped data files are found at run time.
petmoco_add_test(petmoco_test_host_data_files SOURCES data_files_test.cpp LIBS petmoco::host
  DEFINITIONS PETMOCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PETMOCO_BINARY_DIR="${PROJECT_BINARY_DIR}"
              PETMOCO_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
