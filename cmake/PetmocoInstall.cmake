# SPDX-License-Identifier: MIT
# Install the host library and its headers, and export petmoco::host for find_package(petmoco).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS petmoco_host petmoco_options EXPORT petmocoTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY host/include/petmoco DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        PATTERN "*.in" EXCLUDE)
install(FILES ${PROJECT_BINARY_DIR}/host/include/petmoco/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/petmoco)
install(EXPORT petmocoTargets NAMESPACE petmoco:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/petmoco)
configure_package_config_file(cmake/petmocoConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/petmocoConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/petmoco)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/petmocoConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/petmocoConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/petmocoConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/petmoco)
