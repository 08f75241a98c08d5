# SPDX-License-Identifier: MIT
# petmoco-capture: libpcap capture/reader that decodes the board protocol with petmoco::proto.
include(GNUInstallDirs)
# The analysis (frames -> decode -> pairing -> summary) as a library, for the tool and the fuzz
# targets.
add_library(petmoco_capture_analyzer STATIC analyzer.cpp)
target_include_directories(petmoco_capture_analyzer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(petmoco_capture_analyzer PUBLIC petmoco::host PRIVATE petmoco::options)
add_executable(petmoco-capture main.cpp)
target_link_libraries(petmoco-capture PRIVATE petmoco_capture_analyzer petmoco::host
                      petmoco::tool_common CLI11::CLI11 PkgConfig::PCAP petmoco::options)
install(TARGETS petmoco-capture RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
