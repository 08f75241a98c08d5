#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# clang-tidy with the checks of .clang-tidy (at the root) on the host library's sources
# (host/src/**/*.cpp, and through HeaderFilterRegex its headers), using the compile commands of a
# configured build. Prints every finding; exits 0 when there is none, 1 when there is one, 2 on a
# usage error.
#
#   tools/tidy.sh [--build-dir DIR] [--jobs N] [FILE...]   (default: build/, 2 jobs, all of host/src)
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build="${PETMOCO_BUILD_DIR:-$root/build}"
jobs=2
files=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build-dir) build="${2:?}"; shift 2 ;;
    --jobs) jobs="${2:?}"; shift 2 ;;
    -h|--help) sed -n '3,8p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "tidy.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) files+=("$1"); shift ;;
  esac
done
[[ -f "$build/compile_commands.json" ]] || {
  echo "tidy.sh: no $build/compile_commands.json (configure the build first: tools/build.sh)" >&2
  exit 2
}
command -v clang-tidy >/dev/null || { echo "tidy.sh: clang-tidy not found (tools/deps.sh)" >&2; exit 2; }
cd "$root"
if [[ ${#files[@]} -eq 0 ]]; then
  mapfile -t files < <(find host/src -name '*.cpp' | sort)
fi
out=$(mktemp)
trap 'rm -f "$out" "$out.err"' EXIT
# One clang-tidy per file, N at a time; --quiet leaves only the findings. The standard is given
# explicitly: GCC's default is C++17, so CMake writes no -std flag into compile_commands.json, and
# clang would parse the sources as C++14 (every std::optional and std::string_view an error).
# clang-tidy exits non-zero on a compile error or a crash: that fails the run as well.
printf '%s\n' "${files[@]}" |
  xargs -P "$jobs" -I{} clang-tidy -p "$build" --quiet --extra-arg=-std=gnu++17 {} >"$out" 2>"$out.err"
rc=$?
findings=$(grep -E ': (warning|error):' "$out" | sort -u)
if [[ -n "$findings" ]]; then
  printf '%s\n' "$findings" | sed "s|^$root/||"
  echo "tidy.sh: $(printf '%s\n' "$findings" | wc -l) findings in ${#files[@]} files" >&2
  exit 1
fi
if [[ $rc -ne 0 ]]; then
  grep -vE 'warnings? generated|Suppressed|Use -header-filter|^$' "$out.err" | tail -20 >&2
  echo "tidy.sh: clang-tidy failed (exit $rc) without a finding" >&2
  exit 1
fi
echo "tidy.sh: ${#files[@]} files, no findings"
