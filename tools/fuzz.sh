#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# A longer fuzz run with libFuzzer (clang, AddressSanitizer and UBSan) of one target, or of every
# target in turn:  tools/fuzz.sh [TARGET|all] [SECONDS per target, default 300] [libFuzzer args]
# Targets: c3d trc marker_csv geometry trajectory dvrk_datagram ur_packet urscript capture pcap.
# It starts from tests/fuzz/corpus/TARGET and writes what it finds to build-fuzz/corpus/TARGET
# (crashes to build-fuzz/crashes/); the repository's corpus is not touched. To keep new inputs:
#   tools/fuzz.sh --merge TARGET   (minimises build-fuzz/corpus/TARGET into tests/fuzz/corpus)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build="${PETMOCO_FUZZ_BUILD_DIR:-$root/build-fuzz}"
all=(c3d trc marker_csv geometry trajectory dvrk_datagram ur_packet urscript capture pcap)
merge=0
if [ "${1:-}" = "--merge" ]; then
  merge=1
  shift
fi
target="${1:-all}"
seconds="${2:-300}"
shift $(( $# > 2 ? 2 : $# ))
"$root/tools/deps.sh"
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" \
  -DPETMOCO_FUZZ=ON -DPETMOCO_SANITIZE=address,undefined,float-cast-overflow \
  -DPETMOCO_BUILD_RTL_SIM=OFF -DPETMOCO_BUILD_BENCH=OFF > "$build.configure.log" 2>&1 \
  || { cat "$build.configure.log"; exit 1; }
targets=("$target")
[ "$target" = "all" ] && targets=("${all[@]}")
for t in "${targets[@]}"; do
  cmake --build "$build" --target "petmoco_fuzz_$t"
  exe="$build/tests/fuzz/petmoco_fuzz_$t"
  mkdir -p "$build/corpus/$t" "$build/crashes/$t"
  if [ "$merge" = 1 ]; then
    "$exe" -merge=1 "$root/tests/fuzz/corpus/$t" "$build/corpus/$t"
    continue
  fi
  echo "== fuzzing $t for $seconds s"
  "$exe" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="$build/crashes/$t/" "$@" "$build/corpus/$t" "$root/tests/fuzz/corpus/$t"
done
