# SPDX-License-Identifier: MIT
# The files the project ships, found at run time by petmoco::findDataFile (petmoco/data_files.hpp):
# each is copied into the build tree's share/petmoco/ (programs and tests run from the build find
# it above their executables) and installed into share/petmoco/.
include(GNUInstallDirs)

# petmoco_ship_data(<file> [<subfolder>]): ship <file> (relative to the source root) as
# share/petmoco/<subfolder>/<name>.
function(petmoco_ship_data file)
  set(sub "${ARGN}")
  get_filename_component(name "${file}" NAME)
  if(sub STREQUAL "")
    set(dest share/petmoco)
  else()
    set(dest share/petmoco/${sub})
  endif()
  configure_file(${PROJECT_SOURCE_DIR}/${file} ${PROJECT_BINARY_DIR}/${dest}/${name} COPYONLY)
  if(sub STREQUAL "")
    install(FILES ${PROJECT_SOURCE_DIR}/${file} DESTINATION ${CMAKE_INSTALL_DATADIR}/petmoco)
  else()
    install(FILES ${PROJECT_SOURCE_DIR}/${file} DESTINATION ${CMAKE_INSTALL_DATADIR}/petmoco/${sub})
  endif()
endfunction()

petmoco_ship_data(data/geometry/proposed_6_6.cfg geometry)
petmoco_ship_data(data/trajectories/opensim_walk1_treadmill_head.csv trajectories)
petmoco_ship_data(tools/headmotion/plot_headmotion.py)
