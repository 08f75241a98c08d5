# SPDX-License-Identifier: MIT
# Simulated wire: Ethernet/IPv4/UDP/ICMP/ARP frame building and parsing (header-only).
add_library(petmoco_sim_net INTERFACE)
add_library(petmoco::sim_net ALIAS petmoco_sim_net)
target_include_directories(petmoco_sim_net INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(petmoco_sim_net INTERFACE petmoco_host)
