# SPDX-License-Identifier: MIT
# The board core RTL: packets through its byte streams, lint and synthesis.
petmoco_add_rtl_test(NAME petmoco_test_core
  SOURCES core_smoke_test.cpp
  LIBS petmoco_rtl_board_core petmoco::sim_net petmoco::host
  LABELS core)
petmoco_add_rtl_lint(NAME rtl_lint_board_core TOP board_core FILELIST ${PROJECT_SOURCE_DIR}/rtl/core.f)
petmoco_add_rtl_synth(NAME rtl_synth_board_core TOP board_core FILELIST ${PROJECT_SOURCE_DIR}/rtl/core.f)
