# SPDX-License-Identifier: MIT
# petmoco::ur: UR real-time interface packets, framing, URScript commands, the socket client.
target_sources(petmoco_host PRIVATE rt_packet.cpp framer.cpp command.cpp connection.cpp
                                    rt_client.cpp)
