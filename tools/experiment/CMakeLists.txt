# SPDX-License-Identifier: MIT
# petmoco-experiment: the paper's experiments on the lock-step lab. One file per experiment
# (registered with PETMOCO_EXPERIMENT; the order here is the order of `all`), shared helpers for
# running the lab, the analysis, the figures and the report (docs/experiments.md).
include(GNUInstallDirs)
add_executable(petmoco-experiment
  main.cpp experiment.cpp report.cpp lab_run.cpp analysis.cpp plot.cpp
  sine.cpp ramp.cpp replay.cpp coarse.cpp)
target_link_libraries(petmoco-experiment PRIVATE petmoco::sim_cosim petmoco::host CLI11::CLI11
                      petmoco::options)
target_compile_definitions(petmoco-experiment PRIVATE
  PETMOCO_EXPERIMENT_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_experiment.py"
  PETMOCO_TOOLS_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  PETMOCO_TOOLS_INSTALLED_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/petmoco")
install(TARGETS petmoco-experiment RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES plot_experiment.py DESTINATION ${CMAKE_INSTALL_DATADIR}/petmoco)
install(FILES ${PROJECT_SOURCE_DIR}/data/trajectories/opensim_walk1_treadmill_head.csv
        DESTINATION ${CMAKE_INSTALL_DATADIR}/petmoco/trajectories)
