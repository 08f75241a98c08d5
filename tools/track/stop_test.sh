#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# petmoco-track's stops against petmoco-vboard and petmoco-ursim on loopback (docs/safety.md).
#   stop_test.sh TRACK VBOARD URSIM DIR lost   the robot stream stops (ursim SIGSTOP): one stop
#                                              row, the last, and petmoco-track exits 1 at once.
#   stop_test.sh TRACK VBOARD URSIM DIR clear  petmoco-track is stopped (SIGSTOP) for 0.5 s: the stall
#                                              latches a stop that holds until `clear` is typed at
#                                              its input; then it moves again; `stop` ends it (1).
#   stop_test.sh TRACK VBOARD URSIM DIR log    a log that cannot be written: refused before any
#                                              motion (exit 1, no script reaches the robot); a log
#                                              that fills up during the run (a file size limit)
#                                              stops the robot ("log write failed", exit 1).
#   stop_test.sh ... MODE rtde                 the same with the UR5 over RTDE at 500 Hz
#                                              (petmoco-ursim --rtde-port, --robot-interface rtde);
#                                              with clear, the stall also ended the control program
#                                              (its watchdog), and the clear sends it again.
set -euo pipefail
source "$(dirname "$0")/lab_ports.sh"
track=$1 vboard=$2 ursim=$3 dir=$4 mode=$5 interface=${6:-rt}
ursim_rtde=()
[ "$interface" = rtde ] && ursim_rtde=(--rtde-port 0 --period-ms 2)
rm -rf "$dir"
mkdir -p "$dir"
"$vboard" --firmware model --port 0 --amplitudes 1,1,1,1,1,1,0,0 --frequency 0.5 --duration 30 >"$dir/vboard.out" 2>&1 &
vb=$!
"$ursim" --robot-type ur5 --rt-port 0 --dashboard-port 0 "${ursim_rtde[@]}" --duration 30 >"$dir/ursim.out" 2>&1 &
us=$!
tr=
cleanup() {
  [ -n "$us" ] && kill -CONT $us 2>/dev/null || true
  [ -n "$tr" ] && kill -CONT "$tr" 2>/dev/null && kill "$tr" 2>/dev/null
  kill $vb $us 2>/dev/null || true
}
trap cleanup EXIT
lab_ports "$dir" || exit 1
# As e2e_test.sh: a shared CI machine allows a 200 ms measurement age.
# The lost-stream case waits 250 ms for a packet; the stall case 1 s, so that only the stall stops.
timeout_ms=250
[ "$mode" = clear ] && timeout_ms=1000
args=(--board 127.0.0.1 --board-port "$bport" --robot 127.0.0.1 --robot-port "$rport" --yes
      --preload-zero --stale-ms 200 --robot-timeout-ms "$timeout_ms" --log "$dir/log")
if [ "$interface" = rtde ]; then
  [ -n "$dport" ] || { cat "$dir/ursim.out"; exit 1; }
  # The control program's watchdog as long as the wait for the robot (250 ms).
  args=(--robot-interface rtde --rtde-port "$dport" --rtde-watchdog-hz 4 "${args[@]}")
fi
speedl() { grep -c ",speedl," "$dir/log/ur5.csv" || true; }
wait_for() {  # wait_for SECONDS COMMAND...: poll until the command succeeds
  local n=$(( $1 * 10 )); shift
  for _ in $(seq "$n"); do "$@" && return 0; sleep 0.1; done
  return 1
}
moving() { [ "$(speedl)" -gt "$1" ]; }

if [ "$mode" = lost ]; then
  "$track" "${args[@]}" --duration 20 </dev/null >"$dir/track.out" 2>&1 &
  tr=$!
  wait_for 10 moving 50 || { cat "$dir/track.out"; exit 1; }
  kill -STOP $us
  t0=$(date +%s%N)
  rc=0
  wait "$tr" || rc=$?
  tr=
  ms=$(( ($(date +%s%N) - t0) / 1000000 ))
  cat "$dir/track.out"
  echo "exit $rc after $ms ms"
  [ "$rc" = 1 ]
  # One stop for the lost stream, printed once, logged as the last row (a stop command).
  [ "$(grep -c 'STOP robot state stale' "$dir/track.out")" = 1 ]
  [ "$(grep -c ',robot state stale$' "$dir/log/ur5.csv")" = 1 ]
  tail -1 "$dir/log/ur5.csv" | grep -q ',stop,.*,robot state stale$'
  # Within one wait of 250 ms (and the writer's flush), not 25 more waits (6 s).
  [ "$ms" -lt 2000 ]
  exit 0
fi

if [ "$mode" = log ]; then
  # 1. encoder.csv is /dev/full: the header cannot be written, the run is refused at once.
  mkdir -p "$dir/full"
  ln -s /dev/full "$dir/full/encoder.csv"
  full_args=("${args[@]}")
  full_args[${#full_args[@]}-1]="$dir/full"
  rc=0
  "$track" "${full_args[@]}" --duration 5 </dev/null >"$dir/track_full.out" 2>&1 || rc=$?
  cat "$dir/track_full.out"
  [ "$rc" = 1 ]
  grep -q "cannot write $dir/full/encoder.csv" "$dir/track_full.out"
  if grep -q "UR5 loop" "$dir/track_full.out"; then echo "the loop ran"; exit 1; fi
  # 2. Files may not grow past 256 KiB (SIGXFSZ ignored, so a write fails with EFBIG instead):
  #    the rows that no longer fit stop the robot within the writer's flush (0.1 s).
  rc=0
  (trap '' XFSZ; ulimit -f 512; exec "$track" "${args[@]}" --duration 20 </dev/null \
    >"$dir/track.out" 2>&1) || rc=$?
  cat "$dir/track.out"
  echo "exit $rc"
  [ "$rc" = 1 ]
  grep -q 'STOP log write failed' "$dir/track.out"
  # The robot moved before the log filled (encoder.csv reached the limit), then it stopped.
  [ "$(speedl)" -gt 50 ]
  grep -q "writing $dir/log/encoder.csv failed" "$dir/track.out"
  # petmoco-ursim received scripts from the second run only (speedl and the final stops).
  kill -INT $us
  wait $us || true
  us=
  cat "$dir/ursim.out"
  exit 0
fi

[ "$mode" = clear ] || { echo "mode: lost, clear or log" >&2; exit 2; }
mkfifo "$dir/console"
"$track" "${args[@]}" --duration 25 <"$dir/console" >"$dir/track.out" 2>&1 &
tr=$!
exec 3>"$dir/console"
wait_for 10 moving 50 || { cat "$dir/track.out"; exit 1; }
# 0.5 s: longer than the stale limit, short enough that petmoco-ursim keeps the client that did
# not read (it closes one whose unread output passes its bound).
kill -STOP "$tr"
sleep 0.5
kill -CONT "$tr"
wait_for 5 grep -q 'STOP loop stalled' "$dir/track.out" || { cat "$dir/track.out"; exit 1; }
grep -q "type 'clear'" "$dir/track.out"
# Held: no speedl for a second after the stall, though everything is fresh again.
sleep 0.3
held=$(speedl)
sleep 1
[ "$(speedl)" = "$held" ] || { echo "moved without a clear"; exit 1; }
kill -0 "$tr" || { cat "$dir/track.out"; echo "petmoco-track ended while stopped"; exit 1; }
echo clear >&3
wait_for 5 grep -q 'operator cleared the stop (loop stalled)' "$dir/track.out" \
  || { cat "$dir/track.out"; exit 1; }
# RTDE: the control program's watchdog (250 ms) ended the program during the stall; the clear
# sent it again.
if [ "$interface" = rtde ]; then
  grep -q 'the RTDE control program had stopped; sent again' "$dir/track.out" \
    || { cat "$dir/track.out"; exit 1; }
fi
wait_for 5 moving $(( held + 50 )) || { cat "$dir/track.out"; exit 1; }
echo stop >&3
rc=0
wait "$tr" || rc=$?
tr=
exec 3>&-
cat "$dir/track.out"
echo "exit $rc; speedl rows: $held before the clear, $(speedl) in all"
[ "$rc" = 1 ]  # the run had a safety stop
