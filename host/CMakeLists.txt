# SPDX-License-Identifier: MIT
# petmoco::host: the library a control application links. One folder per namespace; each
# host/src/<area>/CMakeLists.txt adds its sources to this target.
configure_file(include/petmoco/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/petmoco/version.hpp @ONLY)
add_library(petmoco_host STATIC src/version.cpp src/data_files.cpp)
add_library(petmoco::host ALIAS petmoco_host)
set_target_properties(petmoco_host PROPERTIES EXPORT_NAME host POSITION_INDEPENDENT_CODE ON)
target_include_directories(petmoco_host PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(petmoco_host PUBLIC cxx_std_17)
target_link_libraries(petmoco_host PUBLIC Eigen3::Eigen Threads::Threads PRIVATE petmoco_options)

set(PETMOCO_HOST_AREAS proto net board kin filter motion ur control rt imaging app)
foreach(area IN LISTS PETMOCO_HOST_AREAS)
  add_subdirectory(src/${area})
endforeach()
