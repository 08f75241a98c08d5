# SPDX-License-Identifier: MIT
# The co-simulation (sim/cosim): the board stepper (skipping against stepping every cycle; the
# model against the RTL) and the lock-step lab (compensation on the real plant, causality,
# determinism, identical host data from both firmwares).
petmoco_add_test(petmoco_test_sim_cosim
  SOURCES board_stepper_test.cpp lab_test.cpp lab_rtde_test.cpp lab_stop_test.cpp
  LIBS petmoco::sim_cosim petmoco::sim_plant petmoco::sim_net petmoco::host
  DEFINITIONS PETMOCO_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}")
