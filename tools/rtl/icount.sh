#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Instructions per evaluation of the Verilated models in a benchmark, counted by callgrind (not
# by a clock, so the figure does not depend on the machine's load).
#   icount.sh BENCH_PROGRAM BENCHMARK_REGEX [MIN_TIME_S]
# Runs the benchmarks that match BENCHMARK_REGEX (Google Benchmark's --benchmark_filter) under
# valgrind --tool=callgrind and prints, for every model's eval_step (V<top>::eval_step, one call
# per evaluation), its calls and the instructions executed inside it, in total and per call.
# The frozen models (tests/rtl/frozen) are driven with two evaluations per clock cycle, the
# others with one: instructions per cycle = per call x evaluations per cycle.
# Example: tools/rtl/icount.sh build/bench/enc/petmoco_bench_enc 'BM_(Rtl|Frozen)Bank8Moving$'
set -euo pipefail
[ $# -ge 2 ] || { sed -n '3,11p' "$0"; exit 2; }
bench="$1" filter="$2" min_time="${3:-0.05}"
command -v valgrind >/dev/null || { echo "icount.sh: valgrind is not installed" >&2; exit 1; }
[ -x "$bench" ] || { echo "icount.sh: $bench is not an executable" >&2; exit 2; }
out=$(mktemp)
trap 'rm -f "$out"' EXIT
valgrind --tool=callgrind --callgrind-out-file="$out" "$bench" --benchmark_filter="$filter" \
  --benchmark_min_time="$min_time" > /dev/null 2>&1 \
  || { echo "icount.sh: the benchmark failed under callgrind" >&2; exit 1; }
# A call's inclusive cost is the line after its "calls=" line; function names are given once in
# full ("cfn=(7) name") and then by number ("cfn=(7)").
awk '
  /^c?fn=\(/ {
    id = $1; sub(/^c?fn=/, "", id); sub(/\).*/, ")", id)
    name = $0; sub(/^c?fn=\([0-9]+\) ?/, "", name)
    if (name != "") names[id] = name
    if ($1 ~ /^cfn=/) target = id
    next
  }
  /^calls=/ { split($1, c, "="); pending = c[2]; next }
  pending != "" {
    n = names[target]
    if (n ~ /::eval_step\(\)$/) { calls[n] += pending; ir[n] += $2 }
    pending = ""
  }
  END {
    printf "%-28s %12s %16s %10s\n", "model", "calls", "instructions", "per call"
    for (n in calls) {
      m = n; sub(/::eval_step\(\)$/, "", m)
      printf "%-28s %12d %16d %10.1f\n", m, calls[n], ir[n], ir[n] / calls[n]
    }
  }' "$out"
