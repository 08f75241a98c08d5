# SPDX-License-Identifier: MIT
# petmoco::control: the compensation law, the head-replay law, the safety monitors.
petmoco_add_test(petmoco_test_host_control
  SOURCES compensation_test.cpp predictive_test.cpp head_replay_test.cpp safety_test.cpp
          safety_threshold_test.cpp plausibility_test.cpp
  LIBS petmoco::host)
