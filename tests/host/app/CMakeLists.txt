# SPDX-License-Identifier: MIT
# petmoco::app: the encoder interface, the UR5 loop, the head-replay loop's stops, their allocation
# freedom, and the adapters (the board adapter over the in-process board-core model).
# allocation_test.cpp counts allocations with the test-support counting operator new.
petmoco_add_test(petmoco_test_host_app
  SOURCES encoder_interface_test.cpp ur5_loop_test.cpp allocation_test.cpp
          adapters_test.cpp count_rate_firmware_test.cpp run_log_test.cpp
          head_replay_loop_test.cpp
  LIBS petmoco::host petmoco::sim_cosim)
