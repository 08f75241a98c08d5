# SPDX-License-Identifier: MIT
# The UR simulator (sim/ursim): kinematics, controller dynamics and safety, in-process connection,
# the TCP server with the socket client, and petmoco-ursim / petmoco-ur end to end (child
# processes). SERIAL: loopback TCP at 125 Hz on wall time.
set(definitions "")
if(TARGET petmoco-ursim AND TARGET petmoco-ur)
  set(definitions PETMOCO_URSIM_EXE="$<TARGET_FILE:petmoco-ursim>"
                  PETMOCO_UR_EXE="$<TARGET_FILE:petmoco-ur>")
endif()
petmoco_add_test(petmoco_test_sim_ursim
  SOURCES kinematics_test.cpp controller_test.cpp controller_multi_axis_test.cpp lockstep_test.cpp
          server_test.cpp rtde_test.cpp attack_test.cpp
  LIBS petmoco::sim_ursim petmoco::host
  DEFINITIONS ${definitions} SERIAL)
if(TARGET petmoco-ursim AND TARGET petmoco-ur)
  add_dependencies(petmoco_test_sim_ursim petmoco-ursim petmoco-ur)
endif()
