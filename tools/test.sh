#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Build, then run every test (ctest), except the long soak runs (label "soak") and the mutation
# run (label "mutation", tools/mutate.sh).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build="${PETMOCO_BUILD_DIR:-$root/build}"
"$root/tools/build.sh"
ctest --test-dir "$build" --output-on-failure -j "$(nproc)" -LE 'soak|mutation' "$@"
