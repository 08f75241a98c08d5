#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# End to end: petmoco-track against petmoco-vboard (C++ model backend) and petmoco-ursim on
# loopback, 2 s; passes if it exits 0, logged speedl cycles, and every log's t_s counts seconds
# from the run's start as in the simulation's logs (docs/experiments.md, "Logs"), not the steady
# clock's time since boot. Usage: e2e_test.sh TRACK VBOARD URSIM DIR
set -euo pipefail
source "$(dirname "$0")/lab_ports.sh"
track=$1 vboard=$2 ursim=$3 dir=$4
mkdir -p "$dir"
"$vboard" --firmware model --port 0 --amplitudes 1,1,1,1,1,1,0,0 --frequency 0.5 --duration 20 >"$dir/vboard.out" 2>&1 &
vb=$!
"$ursim" --robot-type ur5 --rt-port 0 --dashboard-port 0 --duration 20 >"$dir/ursim.out" 2>&1 &
us=$!
trap 'kill $vb $us 2>/dev/null || true' EXIT
lab_ports "$dir" || exit 1
# A shared CI machine cannot keep a 1 kHz UDP loop on time; the test checks the plumbing, so it
# allows a 200 ms measurement age (the default 20 ms stop is tested in tests/host/control).
"$track" --board 127.0.0.1 --board-port "$bport" --robot 127.0.0.1 --robot-port "$rport" --yes \
  --preload-zero --duration 2 --stale-ms 200 --head-robot "127.0.0.1:$rport" --log "$dir/log"
n=$(grep -c ",speedl," "$dir/log/ur5.csv")
echo "speedl cycles: $n"
[ "$n" -gt 100 ]
# t_s: from about 0 (the log opens 0.1 s before the UR5 loop starts) to about the end of the
# 2 s run (the steady clock counts from boot: hours).
for f in encoder ur5 ur3; do
  awk -F, -v f="$f" 'NR == 1 { bad = $1 != "t_s"; next }
                     NR == 2 { first = $1 } { last = $1 }
                     END { printf "%s.csv: t_s %s .. %s\n", f, first, last
                           exit !(!bad && NR > 2 && first >= 0 && first < 2 && last > first && last < 10) }' \
    "$dir/log/$f.csv"
done
