# SPDX-License-Identifier: MIT
# Verilated firmware tops (one model per top, shared by tests, tools and benchmarks) and the
# harness that owns a Verilated model.
add_library(petmoco_rtl_harness INTERFACE)
add_library(petmoco::rtl_harness ALIAS petmoco_rtl_harness)
target_include_directories(petmoco_rtl_harness INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

petmoco_verilate(TARGET petmoco_rtl_enc_channel TOP enc_channel
                 FILELIST ${PROJECT_SOURCE_DIR}/rtl/enc_channel.f)
petmoco_verilate(TARGET petmoco_rtl_enc_bank TOP enc_bank
                 FILELIST ${PROJECT_SOURCE_DIR}/rtl/enc_bank.f)
target_link_libraries(petmoco_rtl_enc_channel PUBLIC petmoco_rtl_harness)
target_link_libraries(petmoco_rtl_enc_bank PUBLIC petmoco_rtl_harness)
petmoco_verilate(TARGET petmoco_rtl_board_core TOP board_core
                 FILELIST ${PROJECT_SOURCE_DIR}/rtl/core.f)
target_link_libraries(petmoco_rtl_board_core PUBLIC petmoco_rtl_harness)
petmoco_verilate(TARGET petmoco_rtl_prom_if TOP prom_if FILELIST ${PROJECT_SOURCE_DIR}/rtl/prom.f)
target_link_libraries(petmoco_rtl_prom_if PUBLIC petmoco_rtl_harness)
add_subdirectory(board)
