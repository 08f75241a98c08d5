#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# petmoco-track --robot-interface rtde against petmoco-vboard and petmoco-ursim (RTDE at 500 Hz)
# on loopback, separate processes (docs/ur.md, "petmoco-track over RTDE").
#   rtde_test.sh TRACK VBOARD URSIM DIR track    2 s of tracking: exit 0, speedl rows at 500 Hz (one
#                                                loop cycle per data package), the last row a stop,
#                                                the control program ended by a stopl one-liner
#                                                (ursim ran two scripts: the program and the stopl).
#   rtde_test.sh TRACK VBOARD URSIM DIR refused  set-ups the controller refuses, each a clear error
#                                                and exit 1 before any motion: the input registers
#                                                IN_USE by another RTDE client, a CB3 (125 Hz) asked
#                                                for 500 Hz, no RTDE server on the port.
# A lost RTDE stream: stop_test.sh ... lost rtde.
set -euo pipefail
source "$(dirname "$0")/lab_ports.sh"
track=$1 vboard=$2 ursim=$3 dir=$4 mode=$5
rm -rf "$dir"
mkdir -p "$dir"
ursim_args=(--robot-type ur5 --rt-port 0 --dashboard-port 0 --rtde-port 0 --period-ms 2)
[ "$mode" = refused ] && ursim_args=(--robot-type ur5 --rt-port 0 --dashboard-port 0 --rtde-port 0 --period-ms 8)
"$vboard" --firmware model --port 0 --amplitudes 1,1,1,1,1,1,0,0 --frequency 0.5 --duration 30 >"$dir/vboard.out" 2>&1 &
vb=$!
"$ursim" "${ursim_args[@]}" --duration 30 >"$dir/ursim.out" 2>&1 &
us=$!
tr=
holder=
cleanup() {
  [ -n "$us" ] && kill -CONT $us 2>/dev/null || true
  [ -n "$tr" ] && kill "$tr" 2>/dev/null || true
  [ -n "$holder" ] && kill "$holder" 2>/dev/null || true
  kill $vb $us 2>/dev/null || true
}
trap cleanup EXIT
lab_ports "$dir" || exit 1
[ -n "$dport" ] || { cat "$dir/ursim.out"; exit 1; }
# As e2e_test.sh and stop_test.sh: a shared CI machine allows a 200 ms measurement age, a 250 ms
# wait for the robot, and the control program's watchdog as long (4 Hz). The tracking run checks
# the plumbing, not the stale limit (tests/host/control, stop_test.sh): a load of 10-15 held the
# 1 kHz encoder thread for 200 ms at times, so there the measurement may be 500 ms old.
stale_ms=200
[ "$mode" = track ] && stale_ms=500
args=(--board 127.0.0.1 --board-port "$bport" --robot 127.0.0.1 --robot-port "$rport"
      --robot-interface rtde --rtde-port "$dport" --yes --preload-zero --stale-ms "$stale_ms"
      --robot-timeout-ms 250 --rtde-watchdog-hz 4)
speedl() { local n; n=$(grep -c ",speedl," "$1" 2>/dev/null) || true; echo "${n:-0}"; }
wait_for() {  # wait_for SECONDS COMMAND...: poll until the command succeeds
  local n=$(( $1 * 10 )); shift
  for _ in $(seq "$n"); do "$@" && return 0; sleep 0.1; done
  return 1
}
moving() { [ "$(speedl "$dir/log/ur5.csv")" -gt "$1" ]; }
ursim_summary() {  # ends petmoco-ursim and prints its summary line
  kill -INT $us
  wait $us || true
  us=
  cat "$dir/ursim.out"
}

if [ "$mode" = track ]; then
  rc=0
  "$track" "${args[@]}" --duration 2 --log "$dir/log" </dev/null >"$dir/track.out" 2>&1 || rc=$?
  cat "$dir/track.out"
  [ "$rc" = 0 ] || { echo "exit $rc"; exit 1; }
  grep -q "UR controller: RTDE 127.0.0.1:$dport (URControl 5\..*500 Hz), control program to 127.0.0.1:$rport" "$dir/track.out"
  grep -q "the RTDE control program plays" "$dir/track.out"
  grep -q "the RTDE control program was ended by stopl" "$dir/track.out"
  # 2 s at 500 Hz: far more cycles than the 125 Hz interface could give (275 in 2.2 s). Each cycle
  # answers one data package: cycles + packages missed (by the robot's clock) cover the run.
  n=$(speedl "$dir/log/ur5.csv")
  cycles=$(sed -n 's/.*UR5 loop \([0-9]*\) cycles, packets missed \([0-9]*\).*/\1/p' "$dir/track.out")
  missed=$(sed -n 's/.*UR5 loop \([0-9]*\) cycles, packets missed \([0-9]*\).*/\2/p' "$dir/track.out")
  echo "speedl rows $n, cycles $cycles, packages missed $missed"
  [ "$n" -gt 500 ]
  [ $(( cycles + missed )) -gt 950 ]
  # The end: stop rows (the operator's stop of --duration), the last one a stop.
  tail -1 "$dir/log/ur5.csv" | grep -q ',stop,'
  ursim_summary
  # The control program and the final stopl, nothing else; one RTDE client.
  grep -q "scripts accepted 2 rejected 0 .* rtde clients 1 " "$dir/ursim.out"
  exit 0
fi

[ "$mode" = refused ] || { echo "mode: track or refused" >&2; exit 2; }
# This petmoco-ursim is a CB3 (125 Hz, URControl 3.14).
# 1. 500 Hz asked of a 125 Hz controller: refused before anything is started.
rc=0
"$track" "${args[@]}" --duration 1 </dev/null >"$dir/cb3.out" 2>&1 || rc=$?
cat "$dir/cb3.out"
[ "$rc" = 1 ]
grep -q "petmoco-track: rtde: the controller (URControl 3.14) runs at 125 Hz, below the output frequency asked for (500 Hz" "$dir/cb3.out"
# 2. The input registers IN_USE: another RTDE client (a petmoco-track on the lock-step lab
#    cannot hold them, so a second petmoco-track does, against a 500 Hz petmoco-ursim).
kill $us; wait $us 2>/dev/null || true
"$ursim" --robot-type ur5 --rt-port 0 --dashboard-port 0 --rtde-port 0 --period-ms 2 --duration 30 >"$dir/ursim.out" 2>&1 &
us=$!
wait_for 5 grep -q "^petmoco-ursim: rt" "$dir/ursim.out" || { cat "$dir/ursim.out"; exit 1; }
ursim_ports "$dir/ursim.out"
args=(--board 127.0.0.1 --board-port "$bport" --robot 127.0.0.1 --robot-port "$rport"
      --robot-interface rtde --rtde-port "$dport" --yes --preload-zero --stale-ms 200
      --robot-timeout-ms 250 --rtde-watchdog-hz 4)
"$track" "${args[@]}" --duration 20 --log "$dir/log" </dev/null >"$dir/holder.out" 2>&1 &
holder=$!
wait_for 10 moving 10 || { cat "$dir/holder.out"; exit 1; }
rc=0
"$track" "${args[@]}" --duration 1 </dev/null >"$dir/in_use.out" 2>&1 || rc=$?
cat "$dir/in_use.out"
[ "$rc" = 1 ]
grep -q "petmoco-track: rtde: input variable 'input_int_register_24' is IN_USE" "$dir/in_use.out"
if grep -q "UR5 loop" "$dir/in_use.out"; then echo "the loop ran"; exit 1; fi
kill -INT $holder
wait $holder || true
holder=
# 3. Nothing on the RTDE port (a controller without RTDE, or a wrong port): a clear error.
closed_args=()
for a in "${args[@]}"; do [ "$a" = "$dport" ] && a=1; closed_args+=("$a"); done
rc=0
"$track" "${closed_args[@]}" --duration 1 </dev/null >"$dir/closed.out" 2>&1 || rc=$?
cat "$dir/closed.out"
[ "$rc" = 1 ]
grep -q "petmoco-track: ur: connect 127.0.0.1:1: Connection refused" "$dir/closed.out"
exit 0
