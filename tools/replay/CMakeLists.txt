# SPDX-License-Identifier: MIT
# petmoco-replay: the UR3 head replay as its own process (the virtual lab's third program).
include(GNUInstallDirs)
add_executable(petmoco-replay main.cpp)
target_link_libraries(petmoco-replay PRIVATE petmoco::host petmoco::tool_common CLI11::CLI11
                      petmoco::options)
install(TARGETS petmoco-replay RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
