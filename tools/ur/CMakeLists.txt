# SPDX-License-Identifier: MIT
# petmoco-ur: UR real-time interface client (status as JSON).
include(GNUInstallDirs)
add_executable(petmoco-ur main.cpp json.cpp)
target_link_libraries(petmoco-ur PRIVATE petmoco::host petmoco::tool_common CLI11::CLI11
                      petmoco::options)
install(TARGETS petmoco-ur RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
