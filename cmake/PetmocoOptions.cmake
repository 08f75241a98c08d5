# SPDX-License-Identifier: MIT
# Compile options shared by every petmoco target, as an interface target (no global flags).
add_library(petmoco_options INTERFACE)
add_library(petmoco::options ALIAS petmoco_options)
target_compile_features(petmoco_options INTERFACE cxx_std_17)
target_compile_options(petmoco_options INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# A sanitizer build (tools/sanitize.sh): -DPETMOCO_SANITIZE=address,undefined,float-cast-overflow
# instruments every target that links petmoco::options, and any report ends the process.
set(PETMOCO_SANITIZE "" CACHE STRING
    "Comma-separated -fsanitize= list for every petmoco target (empty: none)")
if(PETMOCO_SANITIZE)
  # -g1 (line tables): the reports name file and line, at a fraction of -g's compile time.
  target_compile_options(petmoco_options INTERFACE -fsanitize=${PETMOCO_SANITIZE}
                         -fno-sanitize-recover=all -fno-omit-frame-pointer -g1)
  target_link_options(petmoco_options INTERFACE -fsanitize=${PETMOCO_SANITIZE})
endif()
# compile_commands.json in the build folder, for tools/tidy.sh (clang-tidy) and editors.
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
