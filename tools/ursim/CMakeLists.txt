# SPDX-License-Identifier: MIT
# petmoco-ursim: the UR controller simulator on TCP (real-time port and dashboard).
include(GNUInstallDirs)
add_executable(petmoco-ursim main.cpp)
target_link_libraries(petmoco-ursim PRIVATE petmoco::sim_cosim petmoco::sim_ursim petmoco::host
                      petmoco::tool_common CLI11::CLI11
                      petmoco::options)
install(TARGETS petmoco-ursim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
