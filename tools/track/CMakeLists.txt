# SPDX-License-Identifier: MIT
# petmoco-track: the compensation app (encoder interface 1 kHz + UR5 loop 125 Hz) against a real
# board and UR5, or in a lock-step simulation (--simulate).
include(GNUInstallDirs)
add_executable(petmoco-track main.cpp simulation.cpp hardware.cpp robot_link.cpp
               operator_console.cpp)
target_link_libraries(petmoco-track PRIVATE petmoco::sim_cosim petmoco::host petmoco::tool_common
                      CLI11::CLI11
                      petmoco::options)
install(TARGETS petmoco-track RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(PETMOCO_BUILD_TESTS)
  # The whole system in lock step for 3 s: exits 0 only if no safety stop occurred.
  add_test(NAME petmoco_track.simulate COMMAND petmoco-track --simulate --duration 3)
  # The same with the UR5 on RTDE at 500 Hz (client, session, control program).
  add_test(NAME petmoco_track.simulate_rtde
           COMMAND petmoco-track --simulate --duration 3 --robot-interface rtde)
  add_test(NAME petmoco_track.usage_error COMMAND petmoco-track --board 127.0.0.1)
  # Nothing answers on 127.0.0.2: discovery times out, a runtime failure (exit 1), no motion.
  add_test(NAME petmoco_track.hardware_mode_fails_cleanly_without_a_board
           COMMAND petmoco-track --board 127.0.0.2 --robot 127.0.0.2 --yes)
  set_tests_properties(petmoco_track.simulate petmoco_track.simulate_rtde PROPERTIES
                       LABELS "tools;tools/track")
  set_tests_properties(petmoco_track.usage_error PROPERTIES LABELS "tools;tools/track" WILL_FAIL TRUE)
  set_tests_properties(petmoco_track.hardware_mode_fails_cleanly_without_a_board PROPERTIES
                       LABELS "tools;tools/track" PASS_REGULAR_EXPRESSION "^petmoco-track: ")
endif()
if(PETMOCO_BUILD_TESTS AND TARGET petmoco-vboard AND TARGET petmoco-ursim)
  add_test(NAME petmoco_track.e2e_vboard_ursim
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/e2e_test.sh $<TARGET_FILE:petmoco-track>
                   $<TARGET_FILE:petmoco-vboard> $<TARGET_FILE:petmoco-ursim>
                   ${CMAKE_CURRENT_BINARY_DIR}/e2e)
  # Alone (not next to other tests): three processes and real-time pacing.
  set_tests_properties(petmoco_track.e2e_vboard_ursim PROPERTIES LABELS "tools;tools/track" TIMEOUT 30 RUN_SERIAL TRUE)
  # The stops of docs/safety.md end to end: a lost robot stream, a stall held until `clear`.
  foreach(mode lost clear log)
    set(name petmoco_track.robot_stream_lost)
    if(mode STREQUAL "clear")
      set(name petmoco_track.stop_holds_until_clear)
    elseif(mode STREQUAL "log")
      set(name petmoco_track.log_refused_or_full_stops)
    endif()
    add_test(NAME ${name}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/stop_test.sh $<TARGET_FILE:petmoco-track>
                     $<TARGET_FILE:petmoco-vboard> $<TARGET_FILE:petmoco-ursim>
                     ${CMAKE_CURRENT_BINARY_DIR}/stop_${mode} ${mode})
    set_tests_properties(${name} PROPERTIES LABELS "tools;tools/track" TIMEOUT 60 RUN_SERIAL TRUE)
  endforeach()
  # The UR5 over RTDE at 500 Hz (petmoco-ursim --rtde-port --period-ms 2, separate processes):
  # tracks and ends the control program; refused set-ups exit 1; a lost stream stops at once.
  foreach(mode track refused)
    add_test(NAME petmoco_track.rtde_${mode}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/rtde_test.sh $<TARGET_FILE:petmoco-track>
                     $<TARGET_FILE:petmoco-vboard> $<TARGET_FILE:petmoco-ursim>
                     ${CMAKE_CURRENT_BINARY_DIR}/rtde_${mode} ${mode})
    set_tests_properties(petmoco_track.rtde_${mode} PROPERTIES LABELS "tools;tools/track"
                         TIMEOUT 60 RUN_SERIAL TRUE)
  endforeach()
  foreach(mode lost clear)
    add_test(NAME petmoco_track.rtde_${mode}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/stop_test.sh $<TARGET_FILE:petmoco-track>
                     $<TARGET_FILE:petmoco-vboard> $<TARGET_FILE:petmoco-ursim>
                     ${CMAKE_CURRENT_BINARY_DIR}/stop_rtde_${mode} ${mode} rtde)
    set_tests_properties(petmoco_track.rtde_${mode} PROPERTIES LABELS "tools;tools/track"
                         TIMEOUT 60 RUN_SERIAL TRUE)
  endforeach()
endif()
if(PETMOCO_BUILD_TESTS AND TARGET petmoco-vboard AND TARGET petmoco-ursim AND TARGET petmoco-replay)
  # The closed virtual lab: two petmoco-ursim, petmoco-vboard --robots, petmoco-replay and
  # petmoco-track, five processes over UDP and TCP (docs/vboard.md, "The virtual lab").
  add_test(NAME petmoco_track.virtual_lab_closed_loop
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/virtual_lab_test.sh $<TARGET_FILE:petmoco-ursim>
                   $<TARGET_FILE:petmoco-vboard> $<TARGET_FILE:petmoco-replay>
                   $<TARGET_FILE:petmoco-track> ${CMAKE_CURRENT_BINARY_DIR}/virtual_lab 4
                   ${PROJECT_SOURCE_DIR}/data/trajectories/opensim_walk1_treadmill_head.csv)
  # Alone (RUN_SERIAL): five processes pacing to wall time. Under the label "timing", outside
  # tools/test.sh's default run: on a loaded machine the processes stall together for up to
  # 100 ms and the safety stops (frozen or stale measurement, clearance) end the run, as they
  # should (docs/vboard.md, "The virtual lab, closed"). ctest --test-dir build -L timing
  set_tests_properties(petmoco_track.virtual_lab_closed_loop PROPERTIES
                       LABELS "tools;tools/track;timing" TIMEOUT 60 RUN_SERIAL TRUE)
endif()
