# SPDX-License-Identifier: MIT
# petmoco::filter sources (added to petmoco_host).
target_sources(petmoco_host PRIVATE moving_average.cpp savgol.cpp edge_timing_kalman.cpp)
