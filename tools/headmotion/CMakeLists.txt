# SPDX-License-Identifier: MIT
# petmoco-headmotion: head trajectory (pose, velocity, acceleration) from motion-capture markers.
include(GNUInstallDirs)
add_executable(petmoco-headmotion main.cpp)
target_link_libraries(petmoco-headmotion PRIVATE petmoco::host petmoco::tool_common CLI11::CLI11
                      petmoco::options)
install(TARGETS petmoco-headmotion RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
