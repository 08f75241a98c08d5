# SPDX-License-Identifier: MIT
# petmoco-calibrate: the string geometry from a calibration log (robot poses + counts). The
# report library is shared with the calibration experiment.
include(GNUInstallDirs)
add_library(petmoco_calibrate_report STATIC calibration_report.cpp)
target_include_directories(petmoco_calibrate_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(petmoco_calibrate_report PUBLIC petmoco::host PRIVATE petmoco::options)
add_executable(petmoco-calibrate main.cpp)
target_link_libraries(petmoco-calibrate PRIVATE petmoco_calibrate_report petmoco::tool_common CLI11::CLI11
                      petmoco::options)
install(TARGETS petmoco-calibrate RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
