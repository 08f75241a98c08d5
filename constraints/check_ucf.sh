#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Checks that UCFs and a board top agree: every port bit of the top has exactly one NET with a
# LOC and an IOSTANDARD, no NET names a bit the top lacks, and no two NETs share a pin. Several
# UCFs are read as one (the board's pins and one interface board's headers).
#   check_ucf.sh TOP.v FILE.ucf [MORE.ucf ...]
set -euo pipefail
top="$1"; shift
ucf=$(mktemp)
trap 'rm -f "$ucf"' EXIT
cat "$@" > "$ucf"
# Port bits of the top: "name" or "name[k]" for each declared input/output/inout.
ports=$(awk '
  /^[ \t]*(input|output|inout)[ \t]/ {
    line = $0; sub(/\/\/.*/, "", line); gsub(/,/, "", line); sub(/[ \t]+$/, "", line)
    n = split(line, f, /[ \t]+/); name = f[n]; lo = -1; hi = -1
    if (match(line, /\[[0-9]+:[0-9]+\]/)) {
      r = substr(line, RSTART + 1, RLENGTH - 2); split(r, b, ":"); hi = b[1]; lo = b[2]
    }
    if (hi < 0) print name; else for (k = lo; k <= hi; k++) print name "[" k "]"
  }' "$top" | sort)
nets=$(awk '/^NET / && /LOC = / { gsub(/"/, "", $2); print $2 }' "$ucf" | sort)
status=0
missing=$(comm -23 <(echo "$ports") <(echo "$nets"))
extra=$(comm -13 <(echo "$ports") <(echo "$nets"))
dup_nets=$(echo "$nets" | uniq -d)
dup_pins=$(awk '/^NET / && /LOC = / { match($0, /LOC = "[A-Z0-9]+"/); print substr($0, RSTART, RLENGTH) }' "$ucf" | sort | uniq -d)
no_std=$(awk '/^NET / && /LOC = / && !/IOSTANDARD = "LVCMOS33"/ { print $2 }' "$ucf")
[ -z "$missing" ] || { echo "ports without a LOC in $*:"; echo "$missing"; status=1; }
[ -z "$extra" ] || { echo "NETs that are not ports of $top:"; echo "$extra"; status=1; }
[ -z "$dup_nets" ] || { echo "NETs placed twice:"; echo "$dup_nets"; status=1; }
[ -z "$dup_pins" ] || { echo "pins used twice:"; echo "$dup_pins"; status=1; }
[ -z "$no_std" ] || { echo "NETs without IOSTANDARD LVCMOS33:"; echo "$no_std"; status=1; }
[ "$status" -eq 0 ] && echo "$(echo "$ports" | wc -l) port bits placed, one pin each"
exit "$status"
