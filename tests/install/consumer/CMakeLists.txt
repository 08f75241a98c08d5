# SPDX-License-Identifier: MIT
# A consumer of an installed petmoco: find_package(petmoco) and one program against petmoco::host.
cmake_minimum_required(VERSION 3.21)
project(petmoco_consumer LANGUAGES CXX)
find_package(petmoco 0.1 REQUIRED)
add_executable(petmoco_consumer consumer.cpp)
target_link_libraries(petmoco_consumer PRIVATE petmoco::host)
