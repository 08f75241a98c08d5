#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The ISE script's XST project (constraints/ise_build.sh --project-only) lists exactly the files
# of rtl/board.f, nested lists expanded, and names the include folders.
#   check_ise_project.sh REPO_ROOT OUT_DIR
set -euo pipefail
root="$1" out="$2"
"$root/constraints/ise_build.sh" --project-only --out "$out" > /dev/null
diff <(sed -n 's|^verilog work "\(.*\)"$|\1|p' "$out/fpga1394_top.prj") \
     <("$root/tools/rtl/filelist.sh" "$root/rtl/board.f")
while IFS= read -r dir; do
  grep -q -- "-vlgincdir {.*\"$dir\"" "$out/fpga1394_top.xst" || {
    echo "check_ise_project.sh: include folder $dir missing from the XST options" >&2; exit 1; }
done < <("$root/tools/rtl/filelist.sh" --incdirs "$root/rtl/board.f")
echo "XST project: $(grep -c '^verilog' "$out/fpga1394_top.prj") files of rtl/board.f"
