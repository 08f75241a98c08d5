# SPDX-License-Identifier: MIT
# petmoco-capture: libpcap capture/reader that decodes the board protocol with petmoco::proto.
include(GNUInstallDirs)
add_executable(petmoco-capture main.cpp analyzer.cpp)
target_link_libraries(petmoco-capture PRIVATE petmoco::host CLI11::CLI11 PkgConfig::PCAP
                      petmoco::options)
install(TARGETS petmoco-capture RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
