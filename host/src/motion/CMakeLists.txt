# SPDX-License-Identifier: MIT
# petmoco::motion sources (added to petmoco_host).
target_sources(petmoco_host PRIVATE c3d.cpp head_pose.cpp markers.cpp text_util.cpp trajectory.cpp)
