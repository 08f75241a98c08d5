#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The install as a user sees it: cmake --install the build into a fresh prefix, then configure,
# build and run tests/install/consumer against it with find_package(petmoco), finding the
# installed data through PETMOCO_DATA_DIR.
#   consumer_test.sh <petmoco build dir> <consumer source dir> <work dir>
set -euo pipefail
[ $# -eq 3 ] || { echo "usage: consumer_test.sh BUILD CONSUMER_SRC WORK" >&2; exit 2; }
build=$1
src=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >"$work/install.log"
for f in include/petmoco/version.hpp share/petmoco/geometry/proposed_6_6.cfg \
         lib/cmake/petmoco/petmocoConfig.cmake; do
  [ -f "$work/prefix/$f" ] || { echo "consumer_test: the install has no $f" >&2; exit 1; }
done
if [ -e "$work/prefix/include/petmoco/version.hpp.in" ]; then
  echo "consumer_test: the install holds version.hpp.in" >&2
  exit 1
fi
cmake -S "$src" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$work/prefix" >"$work/configure.log" 2>&1 ||
  { cat "$work/configure.log" >&2; exit 1; }
cmake --build "$work/build" >"$work/build.log" 2>&1 || { cat "$work/build.log" >&2; exit 1; }
PETMOCO_DATA_DIR="$work/prefix/share/petmoco" "$work/build/petmoco_consumer"
