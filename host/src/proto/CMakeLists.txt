# SPDX-License-Identifier: MIT
# petmoco::proto sources (added to petmoco_host).
target_sources(petmoco_host PRIVATE crc.cpp packet.cpp rt_block.cpp)
