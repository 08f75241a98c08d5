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
          server_test.cpp rtde_test.cpp
  LIBS petmoco::sim_ursim petmoco::host
  DEFINITIONS ${definitions} SERIAL)
# ursim's RTDE server (500 Hz) under attack, bounds relative to a baseline window measured in the
# same test (docs/safety.md section 7): about 15 s of wall-clock measurement, so label "timing",
# outside tools/test.sh's default run (`ctest --test-dir build -L timing`).
petmoco_add_test(petmoco_test_sim_ursim_rtde_attack
  SOURCES rtde_attack_test.cpp
  LIBS petmoco::sim_ursim petmoco::host
  LABELS timing SERIAL)
if(TARGET petmoco-ursim AND TARGET petmoco-ur)
  add_dependencies(petmoco_test_sim_ursim petmoco-ursim petmoco-ur)
endif()
# ursim under attack: what holds on a loaded machine (the server's CPU per cycle, no stall of the
# stream over 250 ms outside the machine's own stalls, the packet count, the attack's input handled
# as documented), about 5 s in all, in the default run. SERIAL: it measures wall-clock gaps. The
# p99 gap goal (<= 10 ms) is a figure of the benchmark petmoco_bench_ursim_attack
# (bench/ur/attack_bench.cpp, docs/safety.md).
petmoco_add_test(petmoco_test_sim_ursim_attack
  SOURCES attack_test.cpp
  LIBS petmoco::sim_ursim petmoco::host
  SERIAL)
