#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The sanitizer build: the host library, the simulators and the tools with their tests, built
# with AddressSanitizer, UndefinedBehaviorSanitizer and float-cast-overflow (RTL simulation off:
# Verilated code is not ours to instrument and is slow under ASan) into build-sanitize/ (or
# $PETMOCO_SANITIZE_BUILD_DIR), then every test of the default run (not soak, mutation or timing)
# runs. Any report (leaks included) aborts the process that triggered it (SIGABRT, never the exit
# 1 of a tool's expected failure). AddressSanitizer's and LeakSanitizer's reports are written to
# <build>/sanitizer-reports/, so that one from a child process whose output a test discards still
# counts; UndefinedBehaviorSanitizer's (GCC's combined runtime ignores its log_path) are counted
# in ctest's full log. Ends with one summary line (tests run, failed, sanitizer reports) and exits
# 1 on a failed test or any report. Extra arguments go to ctest (e.g. -L host/kin). On a shared
# machine: `nice -n 19 tools/sanitize.sh` (docs/safety.md).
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
# AddressSanitizer's reports go to files <reports>/report.<pid> instead of stderr.
reports="$build/sanitizer-reports"
rm -rf "$reports"
mkdir -p "$reports"
export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1:log_path=$reports/report"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:abort_on_error=1"
set +e
ctest --test-dir "$build" --output-on-failure -j "$(nproc)" -LE 'soak|mutation|timing' "$@" \
  2>&1 | tee "$build/sanitize-ctest.log"
rc=${PIPESTATUS[0]}
set -e
tested=$SECONDS
shopt -s nullglob
found=("$reports"/report.*)
for f in "${found[@]}"; do
  echo "petmoco: sanitizer report $f:"
  cat "$f"
done
# ctest's log holds the output of every test, passed ones too.
ubsan=$(grep -c 'runtime error: ' "$build/Testing/Temporary/LastTest.log" || true)
if [ "${ubsan:-0}" -ne 0 ]; then
  echo "petmoco: UndefinedBehaviorSanitizer reports in $build/Testing/Temporary/LastTest.log:"
  grep 'runtime error: ' "$build/Testing/Temporary/LastTest.log"
fi
count=$((${#found[@]} + ${ubsan:-0}))
summary=$(grep -E '^[0-9]+% tests passed, [0-9]+ tests? failed out of [0-9]+' \
  "$build/sanitize-ctest.log" | tail -1 || true)
total=$(sed -nE 's/.* out of ([0-9]+).*/\1/p' <<<"$summary")
failed=$(sed -nE 's/.*passed, ([0-9]+) tests? failed.*/\1/p' <<<"$summary")
echo "petmoco: sanitizer run: ${total:-0} tests, ${failed:-?} failed, $count sanitizer" \
  "reports; build $((built - start)) s, tests $((tested - built)) s (ctest exit $rc)"
if [ "$rc" -ne 0 ] || [ "$count" -ne 0 ] || [ -z "$summary" ]; then
  exit 1
fi
