#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# An installed and then moved petmoco finds its shipped files at run time, and no path of the
# build machine (the source or the build folder) is compiled into the programs.
# Usage: installed_test.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build=$1
src=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
for exe in petmoco-experiment petmoco-track petmoco-replay petmoco-headmotion petmoco-calibrate; do
  bin="$work/prefix/bin/$exe"
  [[ -x "$bin" ]] || { echo "FAIL: $exe not installed"; exit 1; }
  for path in "$src" "$(cd "$build" && pwd)"; do
    if grep -aqF "$path" "$bin"; then
      echo "FAIL: $exe contains the build machine's path $path:"
      grep -aoF "$path" "$bin" | head -3
      exit 1
    fi
  done
done
for f in plot_experiment.py plot_headmotion.py geometry/proposed_6_6.cfg \
         trajectories/opensim_walk1_treadmill_head.csv; do
  [[ -f "$work/prefix/share/petmoco/$f" ]] || { echo "FAIL: share/petmoco/$f not installed"; exit 1; }
done
# Move the installation and run from an unrelated folder: the shipped trajectory and the plotting
# script are found beside the program.
mv "$work/prefix" "$work/moved"
mkdir -p "$work/elsewhere"
cd "$work/elsewhere"
"$work/moved/bin/petmoco-experiment" replay --duration 1.5 --out "$work/out" -q > "$work/run.log"
grep -q "opensim_walk1_treadmill_head.csv" "$work/out/report.md" \
  || { echo "FAIL: the report does not name the shipped trajectory"; exit 1; }
if grep -q "was not drawn" "$work/out/report.md"; then
  echo "FAIL: a figure was not drawn:"
  grep "was not drawn" "$work/out/report.md"
  exit 1
fi
[[ -s "$work/out/replay/replay.png" ]] || { echo "FAIL: replay.png missing"; exit 1; }
# --data-dir replaces the search: an empty folder has no trajectory, a clear runtime error (1).
mkdir -p "$work/empty"
set +e
"$work/moved/bin/petmoco-experiment" replay --duration 1.5 --out "$work/out2" -q \
  --data-dir "$work/empty" 2> "$work/err.log"
rc=$?
set -e
[[ $rc -eq 1 ]] || { echo "FAIL: --data-dir EMPTY exited $rc, expected 1"; exit 1; }
grep -q "not found in $work/empty" "$work/err.log" \
  || { echo "FAIL: unclear error:"; cat "$work/err.log"; exit 1; }
echo "OK: installed, moved, found its files; no build path compiled in"
