#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The main job: build, then run every experiment of the paper on the lock-step lab with the
# shipped head trajectory (petmoco-experiment all) and print the side-by-side table of the paper's
# figures and this run's. The report, logs and figures go to build/experiments/ (report.md).
# Extra arguments go to petmoco-experiment (e.g. --firmware rtl --duration 3; see its --help).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build="${PETMOCO_BUILD_DIR:-$root/build}"
"$root/tools/build.sh"
exec "$build/tools/experiment/petmoco-experiment" all --out "$build/experiments" "$@"
