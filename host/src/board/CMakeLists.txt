# SPDX-License-Identifier: MIT
# petmoco::board sources (added to petmoco_host).
target_sources(petmoco_host PRIVATE encoder_velocity.cpp feedback.cpp board.cpp mcs.cpp prom.cpp)
