# SPDX-License-Identifier: MIT
# The M25P16 PROM interface: RTL against the reference model, the host's programming sequence into
# the M25P16 model, lint and synthesis.
petmoco_add_rtl_test(NAME petmoco_test_rtl_prom SOURCES prom_if_rtl_test.cpp
  LIBS petmoco_rtl_prom_if petmoco::sim_model petmoco::sim_m25p16)
petmoco_add_rtl_lint(NAME rtl_lint_prom_if TOP prom_if FILELIST ${PROJECT_SOURCE_DIR}/rtl/prom.f)
petmoco_add_rtl_synth(NAME rtl_synth_prom_if TOP prom_if FILELIST ${PROJECT_SOURCE_DIR}/rtl/prom.f)
