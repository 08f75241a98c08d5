#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Mutation run (docs/testing.md): for every entry of a mutation list, make one plausible bug in the
# source tree, rebuild the test executables of the entry's test folders incrementally, run those
# tests, and restore the file. A mutant is killed when a test fails, survives when all pass.
#
#   tools/mutate.sh [--build-dir DIR] [--list FILE] [--only REGEX] [--jobs N] [--timeout S]
#                   [--min-score P] [--exclude REGEX] [--no-baseline] [--check]
#
# --check only verifies that every entry still applies (nothing is built or changed): the ctest
# mutation_list_applies runs it in CI, so an edit that moves a mutation's text is noticed at once.
#
# List format (tools/mutations.txt), one entry per line, fields separated by " @@ ":
#   labels @@ file @@ original @@ replacement [@@ anchor]
# labels: comma-separated test folders as ctest labels (host/control, rtl/enc, ...); file: relative
# to the repository; original: text that must occur in the file exactly once (or, with an anchor,
# at least once after the first line containing the anchor, whose first occurrence is mutated);
# replacement: what it becomes. Matching is on text, not line numbers, so entries follow edits;
# an entry whose original text is no longer found (or is ambiguous) fails loudly and the run
# exits non-zero. A "# ..." line before an entry describes it. Lines starting with # are comments.
#
# Exit: 0 if the score (killed / (killed + survived)) is at least --min-score (default 95) and no
# entry failed to apply; 1 otherwise; 2 on a usage error. The file is restored on every exit path,
# including Ctrl-C (trap), and the test executables it built are rebuilt from the restored sources.
set -uo pipefail
export LC_ALL=C  # byte offsets in awk and in bash substrings

root=$(cd "$(dirname "$0")/.." && pwd)
build="${PETMOCO_BUILD_DIR:-$root/build}"
list="$root/tools/mutations.txt"
only=""
jobs=2
timeout=600
min_score=95
# Wall-clock end-to-end tests (child processes paced to real time) are left out: they are slow,
# can fail under load, and the same code paths have in-process tests in the same folders.
exclude='E2e|e2e'
quick_s=5  # run_tests: tests faster than this (s) go first
baseline=1
check=0

usage() {
  awk 'NR > 2 && /^#/ { sub(/^# ?/, ""); print; next } NR > 2 { exit }' "$0"
  echo "defaults: --build-dir $build --list $list --jobs $jobs --timeout $timeout --min-score $min_score --exclude '$exclude'"
}
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build-dir) build=$(cd "${2:?}" && pwd) || exit 2; shift 2 ;;
    --list) list="${2:?}"; shift 2 ;;
    --only) only="${2:?}"; shift 2 ;;
    --jobs) jobs="${2:?}"; shift 2 ;;
    --timeout) timeout="${2:?}"; shift 2 ;;
    --min-score) min_score="${2:?}"; shift 2 ;;
    --exclude) exclude="${2?}"; shift 2 ;;
    --no-baseline) baseline=0; shift ;;
    --check) check=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "mutate.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ -f "$list" ]] || { echo "mutate.sh: no mutation list '$list'" >&2; exit 2; }
[[ $check -eq 1 || -f "$build/CTestTestfile.cmake" ]] || {
  echo "mutate.sh: '$build' is not a configured build (run tools/build.sh first)" >&2; exit 2; }
[[ "$jobs" =~ ^[1-9][0-9]*$ && "$timeout" =~ ^[1-9][0-9]*$ && "$min_score" =~ ^[0-9]+$ ]] || {
  echo "mutate.sh: --jobs, --timeout and --min-score take positive integers" >&2; exit 2; }

work=$(mktemp -d "${TMPDIR:-/tmp}/petmoco-mutate.XXXXXX") || exit 1
log="$work/log"
current=""  # the file under mutation, restored by the trap

restore() {
  if [[ -n "$current" ]]; then
    cp -p "$work/original" "$root/$current" && touch "$root/$current" ||
      echo "mutate.sh: FAILED TO RESTORE $current (a copy is in $work/original)" >&2
    current=""
  fi
}
on_exit() {
  local rc=$?
  restore
  rm -rf "$work"
  exit "$rc"
}
trap on_exit EXIT
trap 'echo "mutate.sh: interrupted; restoring" >&2; exit 130' INT TERM HUP

# The test executables behind a label regex (from ctest's JSON listing), for the rebuild.
targets_for() {
  ctest --test-dir "$build" -N -L "$1" --show-only=json-v1 2>/dev/null | tr -d '\n' |
    grep -o '"command" *: *\[ *"[^"]*"' | sed 's/.*"\([^"]*\)"$/\1/' | xargs -r -n1 basename |
    sort -u
}

# Rebuild the executables of a label regex; 0 on success. Remembers them for the final rebuild.
declare -A built=()
rebuild() {
  local -a t
  mapfile -t t < <(targets_for "$1")
  [[ ${#t[@]} -gt 0 ]] || { echo "no test executables for labels $1" >>"$log"; return 1; }
  local x
  for x in "${t[@]}"; do built[$x]=1; done
  cmake --build "$build" -j "$jobs" --target "${t[@]}" >>"$log" 2>&1
}

# Run the tests of a label regex (not soak, not synthesis, not --exclude); 0 if all pass.
# The quick ones first: the tests that took less than $quick_s s in an earlier run (ctest's cost
# data), so that a mutant a quick test kills is not held up by the long comparisons (ctest starts
# the longest first); only if they all pass, every test of the label. The verdict is the same.
run_tests() {
  local -a ex=()
  [[ -n "$exclude" ]] && ex=(-E "$exclude")
  local costs="$build/Testing/Temporary/CTestCostData.txt" quick_re=""
  if [[ -f "$costs" ]]; then
    quick_re=$(awk -v limit="$quick_s" '/^---/ { exit } NF == 3 && $3 + 0 < limit { print $1 }' \
      "$costs" | sed 's/[][\.*^$+?(){}|]/\\&/g' | paste -sd '|' -)
  fi
  if [[ -n "$quick_re" ]]; then
    ctest --test-dir "$build" -L "$1" -LE 'soak|synth|mutation' -R "^($quick_re)\$" "${ex[@]}" \
      --timeout "$timeout" -j "$jobs" --stop-on-failure --no-tests=ignore >>"$log" 2>&1 || return 1
  fi
  ctest --test-dir "$build" -L "$1" -LE 'soak|synth|mutation' "${ex[@]}" --timeout "$timeout" \
    -j "$jobs" --stop-on-failure >>"$log" 2>&1
}

# Prints "ok OFFSET COUNT LINE" for the occurrence of ORIG to mutate in FILE (the first after the
# start of the anchor's line, or the first in the file), "noanchor" or "notfound" otherwise.
# Texts go through the environment: awk -v would interpret backslashes.
locate() {
  ANCHOR="$2" ORIG="$3" awk '
    { s = s $0 "\n" }
    END {
      a = ENVIRON["ANCHOR"]; o = ENVIRON["ORIG"]; start = 0
      if (a != "") {
        i = index(s, a)
        if (i == 0) { print "noanchor"; exit }
        while (i > 1 && substr(s, i - 1, 1) != "\n") i--
        start = i - 1
      }
      i = index(substr(s, start + 1), o)
      if (i == 0) { print "notfound"; exit }
      pos = start + i - 1
      count = 0; t = s
      while ((k = index(t, o)) > 0) { count++; t = substr(t, k + 1) }
      prefix = substr(s, 1, pos)
      print "ok", pos, count, 1 + gsub(/\n/, "", prefix)
    }' "$1" 2>/dev/null || echo "error"
}

trim() { local s="$1"; s="${s#"${s%%[![:space:]]*}"}"; printf '%s' "${s%"${s##*[![:space:]]}"}"; }

declare -A baseline_ok=()
killed=0 survived=0 stillborn=0 failed=0 n=0
table="$work/table"
printf '%-4s %-9s %-44s %-28s %s\n' "#" "result" "mutation (file:line)" "tests" "description" >"$table"
description=""
lineno=0
while IFS= read -r line || [[ -n "$line" ]]; do
  lineno=$((lineno + 1))
  if [[ "$line" =~ ^[[:space:]]*# ]]; then
    description=$(trim "${line#*#}")
    continue
  fi
  [[ -z "$(trim "$line")" ]] && { description=""; continue; }
  # Split on " @@ ".
  fields=()
  rest="$line"
  while [[ "$rest" == *" @@ "* ]]; do
    fields+=("$(trim "${rest%%" @@ "*}")")
    rest="${rest#*" @@ "}"
  done
  fields+=("$(trim "$rest")")
  entry_desc="$description"
  description=""
  if [[ -n "$only" && ! "$line $entry_desc" =~ $only ]]; then continue; fi
  n=$((n + 1))
  if [[ ${#fields[@]} -lt 4 || ${#fields[@]} -gt 5 ]]; then
    echo "mutate.sh: $list:$lineno: expected 'labels @@ file @@ original @@ replacement [@@ anchor]'" >&2
    printf '%-4s %-9s %-44s %-28s %s\n' "$n" "BAD-ENTRY" "$list:$lineno" "-" "$entry_desc" >>"$table"
    failed=$((failed + 1)); continue
  fi
  labels="${fields[0]}" file="${fields[1]}" orig="${fields[2]}" repl="${fields[3]}"
  anchor="${fields[4]:-}"
  label_re="^(${labels//,/|})\$"
  if [[ ! -f "$root/$file" ]]; then
    echo "mutate.sh: $list:$lineno: $file does not exist" >&2
    printf '%-4s %-9s %-44s %-28s %s\n' "$n" "NO-FILE" "$file" "$labels" "$entry_desc" >>"$table"
    failed=$((failed + 1)); continue
  fi
  # Where the original is (awk, on bytes): after the anchor's line if there is one, else it must
  # be unique in the file.
  read -r status offset count line_of < <(locate "$root/$file" "$anchor" "$orig")
  case "$status" in
    ok) ;;
    noanchor|notfound)
      what="original text"; [[ $status == noanchor ]] && what="anchor '$anchor'"
      echo "mutate.sh: $list:$lineno: $what not found in $file${status/noanchor/}: '$orig'" >&2
      printf '%-4s %-9s %-44s %-28s %s\n' "$n" "NOT-FOUND" "$file" "$labels" "$entry_desc" >>"$table"
      failed=$((failed + 1)); continue ;;
    *)
      echo "mutate.sh: $list:$lineno: cannot read $file" >&2
      printf '%-4s %-9s %-44s %-28s %s\n' "$n" "NO-FILE" "$file" "$labels" "$entry_desc" >>"$table"
      failed=$((failed + 1)); continue ;;
  esac
  if [[ -z "$anchor" && "$count" -gt 1 ]]; then
    echo "mutate.sh: $list:$lineno: '$orig' occurs $count times in $file: add an anchor" >&2
    printf '%-4s %-9s %-44s %-28s %s\n' "$n" "AMBIGUOUS" "$file" "$labels" "$entry_desc" >>"$table"
    failed=$((failed + 1)); continue
  fi
  where="$file:$line_of"
  if [[ "$orig" == "$repl" ]]; then
    echo "mutate.sh: $list:$lineno: the replacement equals the original" >&2
    printf '%-4s %-9s %-44s %-28s %s\n' "$n" "NO-CHANGE" "$where" "$labels" "$entry_desc" >>"$table"
    failed=$((failed + 1)); continue
  fi
  if [[ $check -eq 1 ]]; then
    printf '%-4s %-9s %-44s %-28s %s\n' "$n" "applies" "$where" "$labels" "$entry_desc" >>"$table"
    continue
  fi

  # Baseline: the area's tests must pass unmutated, or every mutant would look killed.
  if [[ $baseline -eq 1 && -z "${baseline_ok[$label_re]:-}" ]]; then
    echo "[baseline] $labels" >&2
    if rebuild "$label_re" && run_tests "$label_re"; then
      baseline_ok[$label_re]=1
    else
      echo "mutate.sh: the tests of $labels fail without a mutation: its entries are not run" >&2
      tail -n 30 "$log" >&2
      baseline_ok[$label_re]=failed
    fi
  fi
  if [[ "${baseline_ok[$label_re]:-}" == failed ]]; then
    printf '%-4s %-9s %-44s %-28s %s\n' "$n" "NO-BASE" "$where" "$labels" "$entry_desc" >>"$table"
    failed=$((failed + 1)); continue
  fi

  IFS= read -r -d '' content <"$root/$file"
  cp -p "$root/$file" "$work/original"
  current="$file"
  printf '%s%s%s' "${content:0:offset}" "$repl" "${content:offset+${#orig}}" >"$root/$file"
  t0=$(date +%s)
  echo "[$n] $where: '$orig' -> '$repl' ($labels)" >&2
  echo "=== [$n] $where: '$orig' -> '$repl'" >>"$log"
  if ! rebuild "$label_re"; then
    result="STILLBORN"  # does not build: not a valid mutant, not scored
    stillborn=$((stillborn + 1))
  elif run_tests "$label_re"; then
    result="SURVIVED"
    survived=$((survived + 1))
  else
    result="killed"
    killed=$((killed + 1))
  fi
  restore
  secs=$(($(date +%s) - t0))
  echo "      $result (${secs} s)" >&2
  printf '%-4s %-9s %-44s %-28s %s\n' "$n" "$result" "$where" "$labels" "$entry_desc" >>"$table"
done <"$list"

if [[ $check -eq 1 ]]; then
  cat "$table"
  echo "mutation list: $((n - failed)) of $n entries apply (${list#"$root/"})"
  [[ $failed -eq 0 && $n -gt 0 ]]
  exit
fi

# The executables built from mutants are rebuilt from the restored sources (every restored file
# is newer than what was built from it, so anything else is rebuilt by the next build anyway).
if [[ ${#built[@]} -gt 0 ]]; then
  cmake --build "$build" -j "$jobs" --target "${!built[@]}" >>"$log" 2>&1 ||
    echo "mutate.sh: final rebuild failed" >&2
fi

cat "$table"
scored=$((killed + survived))
if [[ $scored -gt 0 ]]; then
  score_x10=$((1000 * killed / scored))
  printf 'mutation score: %d killed of %d (%d.%d %%); %d survived, %d stillborn (not built), %d not applied; list %s (%d entries run)\n' \
    "$killed" "$scored" $((score_x10 / 10)) $((score_x10 % 10)) "$survived" "$stillborn" "$failed" \
    "${list#"$root/"}" "$n"
else
  echo "mutation score: nothing scored ($stillborn stillborn, $failed not applied)"
  score_x10=0
fi
[[ $failed -eq 0 && $scored -gt 0 && $score_x10 -ge $((min_score * 10)) ]]
