#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The dependency rule of docs/architecture.md, checked on the #include lines of the source tree:
# which area of host/ and sim/ may include which, and that host includes nothing of sim/, tools/ or
# bench/, sim nothing of tools/ or bench/, tools nothing of bench/. Prints every include that
# breaks the rule and exits 1; exits 0 when there is none.
#
#   tools/check_layers.sh [--root DIR]     (DIR: the tree to check, the repository by default)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
if [ "${1:-}" = "--root" ] && [ $# -eq 2 ]; then
  root=$(cd "$2" && pwd)
elif [ $# -ne 0 ]; then
  echo "usage: tools/check_layers.sh [--root DIR]" >&2
  exit 2
fi
cd "$root"

# The areas an area may include besides itself (host/include/petmoco/<area>, host/src/<area>,
# sim/<area>/include/petmoco/<area>). petmoco/error.hpp and petmoco/version.hpp (no area) are
# open to all. The table is a partial order: no two areas may include each other.
declare -A allowed=(
  # host: the library
  [proto]=""
  [net]="proto"
  [board]="proto net"
  [kin]=""
  [filter]=""
  [motion]="filter"
  [ur]="proto"
  [control]="kin filter motion"
  [rt]=""
  [imaging]="kin"
  [app]="proto net board kin filter motion ur control rt"
  # sim: what pretends to be hardware. A sim area may include any host area but app (only cosim,
  # which runs the whole system in lock step, drives the application loops); listed here are the
  # sim areas it may include. The model is written from the specification and stays independent
  # of the RTL and of every other simulator.
  [model]=""
  [plant]=""
  [simnet]=""
  [ksz8851]=""
  [m25p16]=""
  [pet]=""
  [ursim]="plant"
  [rtl]="model"
  [cosim]="model plant simnet rtl ursim m25p16"
)
host_areas="proto net board kin filter motion ur control rt imaging app"
sim_areas_with_app="cosim"

# The area a source file belongs to (empty: not in host/ or sim/).
area_of() {
  local -a part
  IFS=/ read -r -a part <<<"$1"
  case "$1" in
    host/include/petmoco/*/*) echo "${part[3]}" ;;
    host/src/*/*) echo "${part[2]}" ;;
    sim/*/include/petmoco/*/*) echo "${part[4]}" ;;
    sim/*/*) folder_area "${part[1]}" ;;
    *) echo "" ;;
  esac
}
# A sim folder's area is the name of its include folder (sim/rtl/include/petmoco/rtl: rtl).
folder_area() {
  local inc
  inc=$(find "sim/$1/include/petmoco" -mindepth 1 -maxdepth 1 -type d 2>/dev/null | head -n 1)
  if [ -n "$inc" ]; then basename "$inc"; else echo "$1"; fi
}

violations=0
report() {
  echo "$1:$2: $3" >&2
  violations=$((violations + 1))
}

check_folder_namespace() {
  # Every sim folder is named after its include folder and namespace (sim/<x>: petmoco/<x>/).
  local dir inc
  for dir in sim/*/; do
    dir=${dir%/}
    [ -d "$dir/include/petmoco" ] || continue
    for inc in "$dir"/include/petmoco/*/; do
      inc=$(basename "$inc")
      [ "$inc" = "$(basename "$dir")" ] ||
        report "$dir" 0 "folder $dir holds include/petmoco/$inc: folder and area must agree"
    done
  done
}

# The table itself has no cycle: peel off the areas that include no remaining area.
remaining=" ${!allowed[*]} "
while :; do
  peeled=0
  for a in $remaining; do
    blocked=0
    for b in ${allowed[$a]}; do
      [[ "$remaining" == *" $b "* ]] && blocked=1
    done
    if [ "$blocked" -eq 0 ]; then
      remaining=${remaining/ $a / }
      peeled=1
    fi
  done
  [ "$peeled" -eq 1 ] || break
done
[ -z "${remaining// /}" ] || report tools/check_layers.sh 0 "the table has a cycle among:$remaining"

files=()
while IFS= read -r f; do files+=("$f"); done < <(
  find host sim tools bench -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' \) 2>/dev/null |
    sort)

for f in "${files[@]}"; do
  layer=${f%%/*}
  area=""
  [ "$layer" = host ] || [ "$layer" = sim ] && area=$(area_of "$f")
  while IFS=: read -r line text; do
    [[ "$text" =~ \"([^\"]+)\" ]] || continue
    inc=${BASH_REMATCH[1]}
    case "$inc" in
      */tools/* | tools/* | ../*tools/*)
        [ "$layer" = host ] || [ "$layer" = sim ] && report "$f" "$line" "includes $inc (tools/)" ;;
      */bench/* | bench/* | ../*bench/*)
        [ "$layer" != bench ] && report "$f" "$line" "includes $inc (bench/)" ;;
    esac
    case "$inc" in
      petmoco/*/*) ;;
      *) continue ;;
    esac
    target=${inc#petmoco/}
    target=${target%%/*}
    [ -n "${allowed[$target]+x}" ] || {
      report "$f" "$line" "includes $inc: unknown area '$target' (add it to tools/check_layers.sh)"
      continue
    }
    case "$layer" in
      host)
        if [[ " $host_areas " != *" $target "* ]]; then
          report "$f" "$line" "host area '$area' includes $inc (sim/)"
        elif [ "$target" != "$area" ] && [[ " ${allowed[$area]} " != *" $target "* ]]; then
          report "$f" "$line" "area '$area' may not include '$target' ($inc)"
        fi
        ;;
      sim)
        if [ "$target" = app ] && [[ " $sim_areas_with_app " != *" $area "* ]]; then
          report "$f" "$line" "sim area '$area' includes $inc (app)"
        elif [[ " $host_areas " == *" $target "* ]]; then
          : # a host area
        elif [ "$target" != "$area" ] && [[ " ${allowed[$area]} " != *" $target "* ]]; then
          report "$f" "$line" "sim area '$area' may not include '$target' ($inc)"
        fi
        ;;
    esac
  done < <(grep -n -E '^[[:space:]]*#[[:space:]]*include[[:space:]]*"' "$f" || true)
done
check_folder_namespace

if [ "$violations" -ne 0 ]; then
  echo "check_layers: $violations include(s) break the dependency rule (docs/architecture.md)" >&2
  exit 1
fi
echo "check_layers: ${#files[@]} files, every include keeps the dependency rule"
