# SPDX-License-Identifier: MIT
# petmoco-experiment: short versions of every experiment on both firmwares against bounds from
# the models, the report's files, and the command line end to end.
petmoco_add_test(petmoco_test_tools_experiment
  SOURCES experiment_test.cpp imaging_experiment_test.cpp
  LIBS petmoco_experiments petmoco::sim_cosim petmoco::host
  DEFINITIONS PETMOCO_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}")
if(TARGET petmoco-experiment)
  # The command line: `all` in a very short version writes the report and the side-by-side table.
  add_test(NAME petmoco_experiment.all_short
           COMMAND petmoco-experiment all --duration 1.2 --out ${CMAKE_CURRENT_BINARY_DIR}/all -q)
  # About a minute (the imaging stage): COST starts it early in a parallel run (see PetmocoRtl.cmake).
  set_tests_properties(petmoco_experiment.all_short PROPERTIES LABELS "tools;tools/experiment" COST 500
                       PASS_REGULAR_EXPRESSION "coarse \\| x-y tracking error, max")
  add_test(NAME petmoco_experiment.unknown_name_is_a_usage_error
           COMMAND petmoco-experiment nosuch --out ${CMAKE_CURRENT_BINARY_DIR}/x)
  set_tests_properties(petmoco_experiment.unknown_name_is_a_usage_error PROPERTIES
                       LABELS "tools;tools/experiment" WILL_FAIL TRUE)
  # Installed into a folder of the build tree, moved, run from elsewhere: the shipped files are
  # found beside the program and no build path is compiled in.
  add_test(NAME petmoco_experiment.installed_and_moved_finds_its_files
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/installed_test.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/installed)
  set_tests_properties(petmoco_experiment.installed_and_moved_finds_its_files PROPERTIES
                       LABELS "tools;tools/experiment" TIMEOUT 120)
endif()
