# SPDX-License-Identifier: MIT
# petmoco::net sources (added to petmoco_host).
target_sources(petmoco_host PRIVATE client.cpp fault_injection.cpp in_process.cpp udp_transport.cpp)
