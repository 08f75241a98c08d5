# SPDX-License-Identifier: MIT
# petmoco::control sources (added to petmoco_host).
target_sources(petmoco_host PRIVATE
  compensation.cpp
  predictive.cpp
  head_replay.cpp
  safety.cpp
  plausibility.cpp)
