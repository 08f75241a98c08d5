# SPDX-License-Identifier: MIT
# Every tool's writes checked: stdout on /dev/full and files on /dev/full end in exit 1.
set(tools petmoco-calibrate petmoco-capture petmoco-encdemo petmoco-experiment petmoco-headmotion
          petmoco-regs petmoco-replay petmoco-track petmoco-ur petmoco-ursim petmoco-vboard)
set(exes)
foreach(t ${tools})
  if(TARGET ${t})
    list(APPEND exes $<TARGET_FILE:${t}>)
  endif()
endforeach()
add_test(NAME petmoco_tools.write_errors_exit_one
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/write_errors_test.sh ${CMAKE_CURRENT_BINARY_DIR}/out
                 ${exes})
set_tests_properties(petmoco_tools.write_errors_exit_one PROPERTIES LABELS "tools" TIMEOUT 120)
