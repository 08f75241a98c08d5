# SPDX-License-Identifier: MIT
# Timing margins of the safety defaults (docs/safety.md): discovery round trips against
# petmoco-vboard and the measurement age the 125 Hz loop sees with vboard and ursim.
if(TARGET petmoco-vboard AND TARGET petmoco-ursim)
  add_executable(petmoco_bench_timing_margins timing_margins_bench.cpp)
  target_link_libraries(petmoco_bench_timing_margins PRIVATE petmoco::host petmoco::test_support
                        benchmark::benchmark Threads::Threads petmoco::options)
  target_compile_definitions(petmoco_bench_timing_margins PRIVATE
    PETMOCO_VBOARD_EXE="$<TARGET_FILE:petmoco-vboard>" PETMOCO_URSIM_EXE="$<TARGET_FILE:petmoco-ursim>")
  add_dependencies(petmoco_bench_timing_margins petmoco-vboard petmoco-ursim)
endif()
