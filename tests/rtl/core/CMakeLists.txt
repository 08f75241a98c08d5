# SPDX-License-Identifier: MIT
# The board core RTL: packets through its byte streams, lint and synthesis.
petmoco_add_rtl_test(NAME petmoco_test_rtl_core
  SOURCES core_smoke_test.cpp core_vs_model_test.cpp core_qla_vs_model_test.cpp
          core_frozen_test.cpp core_skip_test.cpp
  LIBS petmoco_rtl_board_core petmoco_rtl_board_core_qla petmoco_rtl_frozen_board_core
       petmoco::sim_net petmoco::sim_model
       petmoco::sim_plant petmoco::host)
# The fuzz soak (10^7 frames; not in CI).
add_test(NAME core_fuzz_soak COMMAND petmoco_test_rtl_core --gtest_filter=*Fuzzed*)
set_tests_properties(core_fuzz_soak PROPERTIES LABELS "soak" ENVIRONMENT "PETMOCO_FUZZ_FRAMES=10000000" TIMEOUT 0)
# The frozen-copy and skipping comparisons over 10^9 cycles (hours; not in CI).
add_test(NAME core_frozen_skip_soak COMMAND petmoco_test_rtl_core --gtest_filter=*Frozen*:*Skip*)
set_tests_properties(core_frozen_skip_soak PROPERTIES LABELS "soak"
                     ENVIRONMENT "PETMOCO_CORE_CYCLES=1000000000" TIMEOUT 0)
petmoco_add_rtl_lint(NAME rtl_lint_board_core TOP board_core FILELIST ${PROJECT_SOURCE_DIR}/rtl/core.f)
petmoco_add_rtl_lint(NAME rtl_lint_board_core_4ch TOP board_core FILELIST ${PROJECT_SOURCE_DIR}/rtl/core.f
                     ARGS -GNumEnc=4 -GHwVersion=32'h514C4131)
petmoco_add_rtl_lint(NAME rtl_lint_board_core_skip TOP board_core FILELIST ${PROJECT_SOURCE_DIR}/rtl/core.f
                     ARGS -GQuietSkip=1)
petmoco_add_rtl_synth(NAME rtl_synth_board_core TOP board_core FILELIST ${PROJECT_SOURCE_DIR}/rtl/core.f)
