# SPDX-License-Identifier: MIT
# petmoco::ur: packet codec against reference-built packets, framing, commands, the socket client.
petmoco_add_test(petmoco_test_host_ur
  SOURCES rt_packet_test.cpp framer_test.cpp command_test.cpp rt_client_test.cpp
          no_allocation_test.cpp rtde_protocol_test.cpp rtde_client_test.cpp
  LIBS petmoco::host)
