# SPDX-License-Identifier: MIT
# Everything that pretends to be hardware.
add_subdirectory(model)
add_subdirectory(plant)
add_subdirectory(pet)
add_subdirectory(simnet)
add_subdirectory(ksz8851)
add_subdirectory(m25p16)
add_subdirectory(ursim)
add_subdirectory(cosim)
if(PETMOCO_BUILD_RTL_SIM)
  add_subdirectory(rtl)
endif()
