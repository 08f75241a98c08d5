# SPDX-License-Identifier: MIT
# Fuzz targets for every file reader and packet decoder (docs/safety.md, "Fuzzing").
#
# Default build: each target is linked with replay_main.cpp and replays its corpus
# (tests/fuzz/corpus/<target>) as a ctest test, label "fuzz"; the sanitizer build runs the same
# replay instrumented. With -DPETMOCO_FUZZ=ON and clang (tools/fuzz.sh) each target is a libFuzzer
# binary petmoco_fuzz_<target> instead.
option(PETMOCO_FUZZ "Build the fuzz targets as libFuzzer binaries (needs clang)" OFF)

set(fuzz_targets c3d trc marker_csv geometry trajectory dvrk_datagram ur_packet urscript)
set(fuzz_libs_c3d petmoco::host)
set(fuzz_libs_trc petmoco::host)
set(fuzz_libs_marker_csv petmoco::host)
set(fuzz_libs_geometry petmoco::host)
set(fuzz_libs_trajectory petmoco::host)
set(fuzz_libs_dvrk_datagram petmoco::host)
set(fuzz_libs_ur_packet petmoco::host)
set(fuzz_libs_urscript petmoco::sim_ursim petmoco::host)
if(TARGET petmoco_capture_analyzer)
  list(APPEND fuzz_targets capture pcap)
  set(fuzz_libs_capture petmoco_capture_analyzer petmoco::host)
  set(fuzz_libs_pcap petmoco_capture_analyzer petmoco::host PkgConfig::PCAP)
endif()

foreach(target IN LISTS fuzz_targets)
  if(PETMOCO_FUZZ)
    add_executable(petmoco_fuzz_${target} fuzz_${target}.cpp)
    target_compile_options(petmoco_fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(petmoco_fuzz_${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(petmoco_fuzz_${target} fuzz_${target}.cpp replay_main.cpp)
    add_test(NAME fuzz_replay_${target}
             COMMAND petmoco_fuzz_${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
    set_tests_properties(fuzz_replay_${target} PROPERTIES LABELS "fuzz")
  endif()
  target_link_libraries(petmoco_fuzz_${target} PRIVATE ${fuzz_libs_${target}} petmoco::options)
endforeach()

# The seed writer (run by hand, see corpus/README.md).
if(TARGET PkgConfig::PCAP AND NOT PETMOCO_FUZZ)
  add_executable(petmoco_fuzz_make_seeds make_seeds.cpp)
  target_include_directories(petmoco_fuzz_make_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_link_libraries(petmoco_fuzz_make_seeds PRIVATE petmoco::host PkgConfig::PCAP
                        petmoco::options)
endif()
