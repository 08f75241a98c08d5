#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Build, then run every benchmark program (Google Benchmark) one after the other, side by side in
# one run so that ratios are comparable. Extra arguments go to every program
# (e.g. --benchmark_filter=Rtl).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build="${PETMOCO_BUILD_DIR:-$root/build}"
"$root/tools/build.sh"
for b in $(find "$build/bench" -maxdepth 2 -type f -name 'petmoco_bench_*' -perm -u+x | sort); do
  echo "== $(basename "$b")"
  "$b" "$@"
done
