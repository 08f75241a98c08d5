# SPDX-License-Identifier: MIT
# petmoco-replay: the UR3 head replay as its own process (the virtual lab's third program).
include(GNUInstallDirs)
add_executable(petmoco-replay main.cpp)
target_link_libraries(petmoco-replay PRIVATE petmoco::host CLI11::CLI11 petmoco::options)
target_compile_definitions(petmoco-replay PRIVATE
  PETMOCO_TOOLS_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  PETMOCO_TOOLS_INSTALLED_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/petmoco")
install(TARGETS petmoco-replay RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
