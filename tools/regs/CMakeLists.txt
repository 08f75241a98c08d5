# SPDX-License-Identifier: MIT
# petmoco-regs: read/write/dump/watch the registers of a board over UDP.
include(GNUInstallDirs)
add_executable(petmoco-regs main.cpp regs_format.cpp)
target_link_libraries(petmoco-regs PRIVATE petmoco::host petmoco::tool_common CLI11::CLI11
                      petmoco::options)
install(TARGETS petmoco-regs RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
