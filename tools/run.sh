#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The main job: build, then run the encoder demo (the 8-channel firmware in Verilator driven by
# string motions). Extra arguments go to petmoco-encdemo (see its --help).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build="${PETMOCO_BUILD_DIR:-$root/build}"
"$root/tools/build.sh"
exec "$build/tools/encdemo/petmoco-encdemo" "$@"
