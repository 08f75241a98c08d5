#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Build, then run every benchmark program (Google Benchmark) one after the other, side by side in
# one run so that ratios are comparable. Extra arguments go to every program
# (e.g. --benchmark_filter=Rtl).
#   tools/bench.sh [ARGS...]     every program, every benchmark (or those ARGS select)
#   tools/bench.sh --rtl-goals   only the figures of the firmware's simulation-speed goals
#                                (issue 11; docs/rtl.md "Simulation speed", docs/vboard.md), as
#                                one table, each rate also as a ratio to the frozen RTL
#                                (tests/rtl/frozen) measured in the same run
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build="${PETMOCO_BUILD_DIR:-$root/build}"
"$root/tools/build.sh"

if [ "${1:-}" = "--rtl-goals" ]; then
  values=$(mktemp)
  trap 'rm -f "$values"' EXIT
  echo "== load (the rates move with it; the ratios to the frozen RTL are the figures to compare)"
  uptime
  # Each group once, as CSV (Google Benchmark's CSV needs the same counters in every row of one
  # run, so benchmarks with other counters run apart): name, 9 fixed columns, then the counters
  # (the header names them). Kept as "benchmark counter value" lines.
  rows=$(mktemp)
  trap 'rm -f "$values" "$rows"' EXIT
  for spec in "enc/petmoco_bench_enc|BM_(Rtl|Frozen)Bank8Moving$" \
              "enc/petmoco_bench_enc|BM_RtlBank8HeadMotionSkipping$" \
              "core/petmoco_bench_core|BM_(Rtl|Frozen)CoreMoving$" \
              "vboard/petmoco_bench_vboard|BM_RealTimeFactorAt1kHzBlockReads/rtl" \
              "vboard/petmoco_bench_vboard|BM_QuadletReadRoundTrip/rtl"; do
    prog=${spec%%|*} filter=${spec#*|}
    echo "== $prog --benchmark_filter='$filter'"
    "$build/bench/$prog" --benchmark_filter="$filter" --benchmark_format=csv > "$rows" 2>/dev/null \
      || { echo "bench.sh: $prog failed" >&2; exit 1; }
    cat "$rows"
    awk -F, 'NR == 1 { gsub(/"/, ""); for (i = 1; i <= NF; ++i) h[i] = $i; next }
             { gsub(/"/, ""); n = $1; sub(/\/(min_time|iterations|real_time).*$/, "", n)
               for (i = 11; i <= NF; ++i) if ($i != "") print n, h[i], $i }' \
      "$rows" >> "$values"
  done
  echo "== issue 11 goals"
  awk '
    { v[$1 " " $2] = $3 }
    function g(b, c) { return v[b " " c] + 0 }
    END {
      bank = g("BM_RtlBank8Moving", "cycles_per_s"); fbank = g("BM_FrozenBank8Moving", "cycles_per_s")
      core = g("BM_RtlCoreMoving", "cycles_per_s"); fcore = g("BM_FrozenCoreMoving", "cycles_per_s")
      printf "%-52s %16s %10s  %s\n", "figure", "value", "x frozen", "goal"
      printf "%-52s %12.2f M/s %9.2fx  %s\n", "bank, every cycle evaluated (BM_RtlBank8Moving)",
             bank / 1e6, (fbank > 0 ? bank / fbank : 0), ">= 25 M/s (8.9x the frozen bank)"
      printf "%-52s %11.1fx real %10s  %s\n", "bank with skipping, head-like motion",
             g("BM_RtlBank8HeadMotionSkipping", "x_real_time"), "", ">= 10x real time"
      printf "%-52s %12.2f M/s %9.2fx  %s\n", "board core, every cycle (BM_RtlCoreMoving)",
             core / 1e6, (fcore > 0 ? core / fcore : 0), ">= 8 M/s (8.9x the frozen core)"
      printf "%-52s %16.4f %10s  %s (max lag %.1f ms, at the stop %.1f ms)\n",
             "vboard RTL, 1 kHz 60-quadlet block reads: RTF",
             g("BM_RealTimeFactorAt1kHzBlockReads/rtl", "rtf"), "", ">= 1",
             g("BM_RealTimeFactorAt1kHzBlockReads/rtl", "max_lag_ms"),
             g("BM_RealTimeFactorAt1kHzBlockReads/rtl", "final_lag_ms")
      printf "%-52s %13.1f us %10s  %s\n", "vboard RTL quadlet round trip p50 (loopback)",
             g("BM_QuadletReadRoundTrip/rtl", "p50_us"), "", "<= 80 us"
      printf "%-52s %16s %10s  %s\n", "CI wall time of tools/test.sh", "(not here)", "",
             "shorter: time .ci/run on a clean clone"
    }' "$values"
  exit 0
fi

for b in $(find "$build/bench" -maxdepth 2 -type f -name 'petmoco_bench_*' -perm -u+x | sort); do
  echo "== $(basename "$b")"
  "$b" "$@"
done
