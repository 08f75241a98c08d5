# SPDX-License-Identifier: MIT
# petmoco: FPGA firmware and host library for robotic motion compensation in PET imaging.
cmake_minimum_required(VERSION 3.21)
project(petmoco VERSION 0.1.0 LANGUAGES CXX)

option(PETMOCO_BUILD_TESTS "Build the GoogleTest suites and register them with ctest" ${PROJECT_IS_TOP_LEVEL})
option(PETMOCO_BUILD_TOOLS "Build the petmoco-* command-line programs" ${PROJECT_IS_TOP_LEVEL})
option(PETMOCO_BUILD_RTL_SIM "Verilate the firmware (needs Verilator 5)" ${PROJECT_IS_TOP_LEVEL})
option(PETMOCO_BUILD_BENCH "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})

# No path of the build machine goes into the programs: __FILE__ (in asserts and in Verilator's
# generated code) is written relative to the source folder, and to build/ for generated files.
# The build folder's map comes last so that it wins when build/ lies inside the source folder.
add_compile_options("-ffile-prefix-map=${PROJECT_SOURCE_DIR}/=" "-ffile-prefix-map=${PROJECT_BINARY_DIR}/=build/")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(PetmocoOptions)
include(PetmocoData)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
if(PETMOCO_BUILD_TOOLS)
  find_package(CLI11 2.1 REQUIRED CONFIG)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(PCAP REQUIRED IMPORTED_TARGET libpcap)
endif()
if(PETMOCO_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  include(PetmocoTest)
  enable_testing()
endif()
if(PETMOCO_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
if(PETMOCO_BUILD_RTL_SIM)
  find_package(verilator 5 REQUIRED HINTS $ENV{VERILATOR_ROOT} /usr/share/verilator)
  include(PetmocoRtl)
endif()

add_subdirectory(host)
add_subdirectory(sim)
if(PETMOCO_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(PETMOCO_BUILD_TESTS OR PETMOCO_BUILD_BENCH)
  add_subdirectory(tests/support)
endif()
if(PETMOCO_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(PETMOCO_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(PetmocoInstall)
