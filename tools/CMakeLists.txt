# SPDX-License-Identifier: MIT
# Command-line programs, one folder each, sharing CLI11 and tools/common.
add_subdirectory(common)
if(PETMOCO_BUILD_RTL_SIM)
  add_subdirectory(encdemo)
  add_subdirectory(vboard)
endif()
add_subdirectory(headmotion)
add_subdirectory(capture)
add_subdirectory(regs)
add_subdirectory(ur)
add_subdirectory(ursim)
add_subdirectory(replay)  # before track: track's five-process test needs petmoco-replay
add_subdirectory(track)
add_subdirectory(calibrate)
add_subdirectory(experiment)
