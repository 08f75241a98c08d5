#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The sanitizer build: the host library, the simulators and the tools with their tests, built
# with AddressSanitizer, UndefinedBehaviorSanitizer and float-cast-overflow (RTL simulation off:
# Verilated code is not ours to instrument and is slow under ASan) into build-sanitize/ (or
# $PETMOCO_SANITIZE_BUILD_DIR), then every test of the default run (not soak, mutation or timing)
# runs. Any report (leaks included) aborts the test that triggered it. Extra arguments go to ctest
# (e.g. -L host/kin). On a shared machine: `nice -n 19 tools/sanitize.sh` (docs/safety.md).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build="${PETMOCO_SANITIZE_BUILD_DIR:-$root/build-sanitize}"
"$root/tools/deps.sh"
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
start=$SECONDS
# -O1 with assertions on (no NDEBUG): the library's and Eigen's own checks run too, and -O1
# compiles the Eigen-heavy sources markedly faster than -O2 while keeping the tests' run time sane.
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1" \
  -DPETMOCO_SANITIZE=address,undefined,float-cast-overflow \
  -DPETMOCO_BUILD_RTL_SIM=OFF -DPETMOCO_BUILD_BENCH=OFF > "$build.configure.log" 2>&1 \
  || { cat "$build.configure.log"; exit 1; }
cmake --build "$build" -j "$(nproc)"
built=$SECONDS
echo "petmoco: sanitizer build took $((built - start)) s"
# Leaks are reported too; a sanitizer report aborts the process so that ctest sees a failure.
export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
rc=0
ctest --test-dir "$build" --output-on-failure -j "$(nproc)" -LE 'soak|mutation|timing' "$@" || rc=$?
echo "petmoco: sanitizer tests took $((SECONDS - built)) s (exit $rc)"
exit $rc
