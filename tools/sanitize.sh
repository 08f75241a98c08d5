#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The sanitizer build: the host library, the simulators and the tools with their tests, built
# with AddressSanitizer, UndefinedBehaviorSanitizer and float-cast-overflow (RTL simulation off:
# Verilated code is not ours to instrument and is slow under ASan) into build-sanitize/ (or
# $PETMOCO_SANITIZE_BUILD_DIR), then every test but the soak runs. Any report fails the test that
# triggered it. Extra arguments go to ctest (e.g. -L host_kin).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build="${PETMOCO_SANITIZE_BUILD_DIR:-$root/build-sanitize}"
"$root/tools/deps.sh"
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" \
  -DPETMOCO_SANITIZE=address,undefined,float-cast-overflow \
  -DPETMOCO_BUILD_RTL_SIM=OFF -DPETMOCO_BUILD_BENCH=OFF > "$build.configure.log" 2>&1 \
  || { cat "$build.configure.log"; exit 1; }
cmake --build "$build" -j "$(nproc)"
# Leaks are reported too; a sanitizer report aborts the process so that ctest sees a failure.
export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
ctest --test-dir "$build" --output-on-failure -j "$(nproc)" -LE soak "$@"
