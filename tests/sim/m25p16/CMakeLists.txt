# SPDX-License-Identifier: MIT
# The M25P16 flash model (sim/m25p16) through a bit-banged SPI master.
petmoco_add_test(petmoco_test_sim_m25p16 SOURCES m25p16_test.cpp LIBS petmoco::sim_m25p16)
