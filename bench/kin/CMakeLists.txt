# SPDX-License-Identifier: MIT
# Benchmarks for kin: FK warm/cold, Eigen's unsupported Levenberg-Marquardt on the same problem,
# IK + Jacobian. Run: build/bench/kin/petmoco_bench_kin
add_executable(petmoco_bench_kin bench_kin.cpp)
target_link_libraries(petmoco_bench_kin PRIVATE petmoco::host benchmark::benchmark petmoco::options)
