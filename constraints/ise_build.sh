#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds the FPGA1394 Rev 2.1 bitstream and SPI PROM image with Xilinx ISE 14.7 (not run in CI:
# ISE is not installed there). From the repository root:
#   constraints/ise_build.sh [--edif FILE.edif] [--out DIR]
# Default: XST synthesizes rtl/board.f (-opt_mode Speed -opt_level 1, as the reference firmware).
# With --edif: the netlist from `yosys -s constraints/synth_board.ys` goes straight to ngdbuild.
# Then ngdbuild (constraints/fpga1394_rev21.ucf), map, par, trce, bitgen (-g UserID:0xFFFFFFFF
# -g TIMER_CFG:0xFFFF) and promgen (-spi -s 2048 -u 0000) for the M25P16 flash: DIR/fpga1394_top.mcs.
set -euo pipefail
part="xc6slx45-fgg484-2"
top="fpga1394_top"
root=$(cd "$(dirname "$0")/.." && pwd)
edif="" out="$root/build/ise"
while [ $# -gt 0 ]; do
  case "$1" in
    --edif) edif=$(cd "$(dirname "$2")" && pwd)/$(basename "$2"); shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) sed -n '3,9p' "$0"; exit 0 ;;
    *) echo "ise_build.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
for tool in xst ngdbuild map par trce bitgen promgen; do
  command -v "$tool" > /dev/null || { echo "ise_build.sh: $tool not found (source ISE's settings64.sh)" >&2; exit 1; }
done
mkdir -p "$out"
cd "$out"

if [ -z "$edif" ]; then
  # XST project: every file of rtl/board.f.
  : > "$top.prj"
  while IFS= read -r line; do
    line="${line%%//*}"; line="$(echo "$line" | xargs)"
    [ -z "$line" ] && continue
    echo "verilog work \"$root/rtl/$line\"" >> "$top.prj"
  done < "$root/rtl/board.f"
  mkdir -p xst/tmp
  cat > "$top.xst" <<XST
set -tmpdir "xst/tmp"
set -xsthdpdir "xst"
run
-ifn $top.prj
-ifmt mixed
-ofn $top
-ofmt NGC
-p $part
-top $top
-opt_mode Speed
-opt_level 1
-iobuf YES
-keep_hierarchy No
XST
  xst -ifn "$top.xst" -ofn "$top.syr"
  netlist="$top.ngc"
else
  netlist="$edif"
fi

ngdbuild -p "$part" -uc "$root/constraints/fpga1394_rev21.ucf" "$netlist" "$top.ngd"
map -p "$part" -w -o "${top}_map.ncd" "$top.ngd" "$top.pcf"
par -w "${top}_map.ncd" "$top.ncd" "$top.pcf"
trce -v 3 -o "$top.twr" "$top.ncd" "$top.pcf"
bitgen -w -g UserID:0xFFFFFFFF -g TIMER_CFG:0xFFFF "$top.ncd" "$top.bit" "$top.pcf"
promgen -w -p mcs -spi -s 2048 -u 0000 "$top.bit" -o "$top.mcs"
echo "ise_build.sh: $out/$top.bit and $out/$top.mcs (timing report $out/$top.twr)"
