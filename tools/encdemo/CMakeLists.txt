# SPDX-License-Identifier: MIT
# petmoco-encdemo: the 8-channel encoder firmware (Verilated RTL or reference model) driven by
# string motions, against the truth.
add_executable(petmoco-encdemo main.cpp)
target_link_libraries(petmoco-encdemo PRIVATE petmoco_rtl_enc_bank petmoco::sim_model petmoco::sim_plant
                      petmoco::host petmoco::tool_common CLI11::CLI11 petmoco::options)
install(TARGETS petmoco-encdemo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
