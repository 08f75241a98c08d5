# SPDX-License-Identifier: MIT
# petmoco::ur: UR real-time interface packets, framing, URScript commands, the socket client;
# RTDE (port 30004): protocol codec, variables, the control program, the client over a stream.
target_sources(petmoco_host PRIVATE rt_packet.cpp framer.cpp command.cpp connection.cpp
                                    rt_client.cpp rtde_protocol.cpp rtde_variables.cpp
                                    rtde_program.cpp tcp_stream.cpp rtde_client.cpp)
