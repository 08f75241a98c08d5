#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Build, then run every test (ctest), except the long soak runs (label "soak") and the mutation
# run (label "mutation", tools/mutate.sh) and the wall-clock goals (label "timing": the RTDE
# server's attack cases, the five-process virtual lab; `ctest --test-dir build -L timing`).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build="${PETMOCO_BUILD_DIR:-$root/build}"
"$root/tools/build.sh"
# Some tests hold wall-clock bounds (loopback servers paced to real time: ursim's p99 gap under
# attack, vboard's pacing, the end-to-end runs) and can miss them when a shared machine stalls. A
# failing test is run again, up to three attempts in all; the output shows every attempt, and a
# failure that repeats still fails the run.
ctest --test-dir "$build" --output-on-failure -j "$(nproc)" -LE 'soak|mutation|timing' \
  --repeat until-pass:3 "$@"
