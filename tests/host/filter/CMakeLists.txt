# SPDX-License-Identifier: MIT
# petmoco::filter: Savitzky-Golay against scipy, the moving average, no allocation per sample.
petmoco_add_test(petmoco_test_host_filter
  SOURCES savgol_test.cpp moving_average_test.cpp no_allocation_test.cpp edge_timing_kalman_test.cpp
  LIBS petmoco::host
  DEFINITIONS PETMOCO_SHARED_DATA_DIR="${PETMOCO_SHARED_DATA_DIR}"
              PETMOCO_TEST_DATA_DIR="${PETMOCO_TEST_DATA_DIR}")
