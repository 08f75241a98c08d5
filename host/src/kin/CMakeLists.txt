# SPDX-License-Identifier: MIT
# petmoco::kin sources (added to petmoco_host).
include(GNUInstallDirs)
target_sources(petmoco_host PRIVATE
  pose.cpp
  string_platform.cpp
  forward_kinematics.cpp
  calibration.cpp
  calibration_log.cpp)
