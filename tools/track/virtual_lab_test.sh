#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The closed virtual lab over UDP and TCP, each part its own process: two petmoco-ursim in the
# lab's scene (UR3 with the helmet, UR5 with the ring), petmoco-vboard taking its strings from the
# two robots' streams, petmoco-replay moving the UR3 through the head trajectory, petmoco-track
# compensating with the UR5. Passes if the track run ends without a safety stop (exit 0), logged
# speedl cycles, the strings saw the head move (the ring-frame x-y of the helmet left 1 mm), and
# the residual stayed within the loop's lag times the head's speed (below).
# Usage: virtual_lab_test.sh URSIM VBOARD REPLAY TRACK DIR SECONDS TRAJECTORY
set -euo pipefail
ursim=$1 vboard=$2 replay=$3 track=$4 dir=$5 seconds=$6 trajectory=$7
mkdir -p "$dir"
# The head starts from rest: the shipped trial starts in mid-stride at 278 mm/s, and a UR3 that
# jumps into it at its 10 m/s^2 speedl ramp leaves the resting UR5 behind by more than the 15.5 mm
# between the nominal clearance and its stop (the lock-step experiments start so too; their
# statistics leave out the first second). Here the trial's motion (relative to its first frame)
# is faded in over the first second, x(t) w(t) with w = 3u^2 - 2u^3 (u = t / 1 s), and its
# velocity and acceleration columns with it (product rule), as a subject at rest who starts to walk.
awk -F, -v OFS=, '/^#/ { print; next }
  !h { h = 1; print; next }
  { t = $1; u = t < 1 ? t : 1; w = 3 * u * u - 2 * u * u * u; w1 = t < 1 ? 6 * u - 6 * u * u : 0
    w2 = t < 1 ? 6 - 12 * u : 0
    for (i = 2; i <= 7; i++) { x = $i; v = $(i + 6); a = $(i + 12)
      $i = w * x; $(i + 6) = w * v + w1 * x; $(i + 12) = w * a + 2 * w1 * v + w2 * x }
    print }' "$trajectory" >"$dir/trajectory.csv"
"$ursim" --robot-type ur3 --lab-scene --rt-port 0 --dashboard-port 0 --duration 60 >"$dir/ur3.out" 2>&1 &
p3=$!
"$ursim" --robot-type ur5 --lab-scene --rt-port 0 --dashboard-port 0 --duration 60 >"$dir/ur5.out" 2>&1 &
p5=$!
trap 'kill $p3 $p5 ${pv:-} ${pr:-} 2>/dev/null || true' EXIT
rtport() { sed -n 's/^petmoco-ursim: rt 127\.0\.0\.1:\([0-9]*\).*/\1/p' "$1" | head -1; }
for _ in $(seq 50); do
  [ -n "$(rtport "$dir/ur3.out")" ] && [ -n "$(rtport "$dir/ur5.out")" ] && break
  sleep 0.1
done
r3=$(rtport "$dir/ur3.out") r5=$(rtport "$dir/ur5.out")
[ -n "$r3" ] && [ -n "$r5" ] || { cat "$dir/ur3.out" "$dir/ur5.out"; exit 1; }
"$vboard" --firmware model --port 0 --robots "127.0.0.1:$r3,127.0.0.1:$r5" \
  --duration 60 >"$dir/vboard.out" 2>&1 &
pv=$!
for _ in $(seq 50); do grep -q "listening on" "$dir/vboard.out" && break; sleep 0.1; done
bport=$(sed -n 's/.*listening on 127\.0\.0\.1:\([0-9]*\).*/\1/p' "$dir/vboard.out" | head -1)
[ -n "$bport" ] || { cat "$dir/vboard.out"; exit 1; }
# The compensation first (it declares the helmet at nominal), then the head replay.
# A shared CI machine cannot keep the 1 kHz UDP loop on time: 200 ms measurement age and 500 ms
# robot silence allowed (the stops themselves are tested in tests/host/control).
"$track" --board 127.0.0.1 --board-port "$bport" --robot 127.0.0.1 --robot-port "$r5" \
  --head-robot "127.0.0.1:$r3" --preload-zero --yes --duration "$seconds" --stale-ms 200 \
  --robot-timeout-ms 500 \
  --log "$dir/track" -q &
pt=$!
sleep 0.3
"$replay" --robot 127.0.0.1 --robot-port "$r3" --yes --duration "$seconds" --robot-timeout-ms 200 \
  --trajectory "$dir/trajectory.csv" --log "$dir/replay" -q &
pr=$!
wait $pt
wait $pr || true
n=$(grep -c ",speedl," "$dir/track/ur5.csv")
echo "speedl cycles: $n"
[ "$n" -gt 100 ]
# The helmet's x-y in the ring frame, measured by the strings, moved by more than 1 mm.
moved=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "fk_x_mm") x = i; if ($i == "fk_y_mm") y = i }; next }
                 { r = sqrt($x * $x + $y * $y); if (r > m) m = r } END { print (m > 1.0) ? 1 : 0 }' \
        "$dir/track/encoder.csv")
echo "strings followed the robots: $moved"
[ "$moved" = 1 ]
# The loop tracked. Without compensation the residual (the helmet in the ring frame, measured by
# the strings) is the head's whole excursion; a loop with lag tau leaves about |x(t) - x(t - tau)|
# <= tau |v|, so over the run mean |e| <= tau x (RMS head speed). tau = 80 ms, the paper's worst
# lag (the lock-step lab measures about 50 ms on this plant, docs/experiments.md; the sockets add
# at most the 1 ms read and one 8 ms robot period). The maximum is bounded by the safety stop at
# 40 mm (no stop, checked above). The residual counts from 0.5 s after the replay started.
vrms=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "xdd_x_m_s") a = i; if ($i == "fresh") f = i }; next }
                $f == 1 { s += $a ^ 2 + $(a + 1) ^ 2 + $(a + 2) ^ 2; n++ }
                END { if (n > 0) printf "%.1f", 1e3 * sqrt(s / n); else print 0 }' "$dir/replay/replay.csv")
mean=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "fk_x_mm") x = i; next }
                t0 == "" { t0 = $1 }
                $1 - t0 > 0.8 { s += sqrt($x ^ 2 + $(x + 1) ^ 2 + $(x + 2) ^ 2); n++ }
                END { if (n > 0) printf "%.2f", s / n; else print 1e9 }' "$dir/track/encoder.csv")
bound=$(awk -v v="$vrms" 'BEGIN { printf "%.2f", 0.080 * v }')
echo "RMS head speed $vrms mm/s; mean xyz residual $mean mm (bound 80 ms x RMS speed = $bound mm)"
awk -v m="$mean" -v b="$bound" -v v="$vrms" 'BEGIN { exit !(v > 50 && m <= b) }'
