#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Expand a Verilog file list the way Verilator's -F reads it, for the tools that do not read file
# lists themselves (yosys, ISE XST).
#   filelist.sh FILE.f            the source files, one absolute path per line
#   filelist.sh --incdirs FILE.f  the include folders (+incdir+), one absolute path per line
# Paths in a list are relative to the list's own folder; a line `-F other.f` expands that list in
# place; '#' and '//' start comments. Exits 1 if a list or a named file does not exist.
set -euo pipefail
want=sources
if [ "${1:-}" = "--incdirs" ]; then want=incdirs; shift; fi
[ $# -eq 1 ] || { echo "usage: filelist.sh [--incdirs] FILE.f" >&2; exit 2; }

expand() {
  local list="$1" dir line
  [ -f "$list" ] || { echo "filelist.sh: no file list $list" >&2; exit 1; }
  dir=$(cd "$(dirname "$list")" && pwd)
  while IFS= read -r line || [ -n "$line" ]; do
    line="${line%%#*}"; line="${line%%//*}"
    line="$(echo "$line" | xargs)"
    [ -z "$line" ] && continue
    case "$line" in
      "-F "*)
        local nested="${line#-F }"
        case "$nested" in /*) ;; *) nested="$dir/$nested" ;; esac
        expand "$nested" ;;
      +incdir+*)
        local inc="${line#+incdir+}"
        case "$inc" in /*) ;; *) inc="$dir/$inc" ;; esac
        [ "$want" = incdirs ] && (cd "$inc" && pwd) ;;
      *)
        case "$line" in /*) ;; *) line="$dir/$line" ;; esac
        [ -f "$line" ] || { echo "filelist.sh: $list names $line, which does not exist" >&2; exit 1; }
        [ "$want" = sources ] && echo "$line" ;;
    esac
  done < "$list"
  return 0
}
expand "$1"
