# SPDX-License-Identifier: MIT
# UR controller simulator: UR5/UR3 kinematics, the controller model (URScript subset, speedl
# semantics, servo lag, safety stops), the in-process connection and the TCP server.
add_library(petmoco_sim_ursim STATIC src/ur_robot.cpp src/script.cpp src/controller.cpp
                                     src/control_program.cpp src/in_process.cpp src/server.cpp
                                     src/rtde_session.cpp src/rtde_in_process.cpp
                                     src/rtde_server.cpp)
add_library(petmoco::sim_ursim ALIAS petmoco_sim_ursim)
target_include_directories(petmoco_sim_ursim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(petmoco_sim_ursim PUBLIC petmoco_host Threads::Threads PRIVATE petmoco_options)
