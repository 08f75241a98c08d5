# SPDX-License-Identifier: MIT
# petmoco-headmotion: head trajectory (pose, velocity, acceleration) from motion-capture markers.
include(GNUInstallDirs)
add_executable(petmoco-headmotion main.cpp)
target_link_libraries(petmoco-headmotion PRIVATE petmoco::host CLI11::CLI11 petmoco::options)
target_compile_definitions(petmoco-headmotion PRIVATE
  PETMOCO_HEADMOTION_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_headmotion.py")
install(TARGETS petmoco-headmotion RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES plot_headmotion.py DESTINATION ${CMAKE_INSTALL_DATADIR}/petmoco)
