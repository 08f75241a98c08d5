# SPDX-License-Identifier: MIT
# petmoco::app sources (added to petmoco_host): the application loops and the adapters from the
# board and UR clients to the control interfaces.
target_sources(petmoco_host PRIVATE
  encoder_interface.cpp
  ur5_loop.cpp
  adapters.cpp
  head_replay_loop.cpp
  run_log.cpp)
