#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Every petmoco-* tool checks its writes (docs/safety.md, section 6): standard output on /dev/full
# (the help, the version, and a real run of each tool that can run alone here) and the files it
# writes (a log or capture on /dev/full) end in exit 1 with a message, never in exit 0.
#   write_errors_test.sh DIR TOOL_EXE...
set -uo pipefail
dir=$1
shift
rm -rf "$dir"
mkdir -p "$dir"
failures=0
# expect_fail NAME COMMAND...: the command (stdout and stderr captured) must exit 1 and say why.
expect_fail() {
  local name=$1
  shift
  local rc=0
  "$@" 2>"$dir/$name.err" || rc=$?
  if [ "$rc" != 1 ]; then
    echo "FAIL $name: exit $rc (expected 1): $*"
    cat "$dir/$name.err"
    failures=$((failures + 1))
  elif ! grep -q "^petmoco-" "$dir/$name.err"; then
    echo "FAIL $name: exit 1 without a message: $*"
    failures=$((failures + 1))
  else
    echo "ok   $name: exit 1: $(tail -1 "$dir/$name.err")"
  fi
}
declare -A exe
for t in "$@"; do exe[$(basename "$t")]=$t; done
for t in "$@"; do
  n=$(basename "$t")
  expect_fail "$n.help" sh -c '"$0" --help >/dev/full' "$t"
  expect_fail "$n.version" sh -c '"$0" --version >/dev/full' "$t"
done
# Real runs whose standard output is /dev/full.
if [ -n "${exe[petmoco-track]:-}" ]; then
  expect_fail track.stdout sh -c '"$0" --simulate --duration 0.5 -q >/dev/full' "${exe[petmoco-track]}"
  # A log folder that cannot be created, and a log file that cannot be written.
  expect_fail track.log_dir "${exe[petmoco-track]}" --simulate --duration 0.5 -q --log /dev/full/log
  mkdir -p "$dir/track_log"
  ln -sf /dev/full "$dir/track_log/ur5.csv"
  expect_fail track.log_file "${exe[petmoco-track]}" --simulate --duration 0.5 -q --log "$dir/track_log"
  # A log that fills up during the run (files limited to 256 KiB, SIGXFSZ ignored so that a write
  # fails with EFBIG): the failed row latches the stop "log write failed" at once, as on hardware;
  # the UR5 is stopped for the rest of the run (no speedl after the stop row), exit 1.
  mkdir -p "$dir/track_fill"
  expect_fail track.log_fills sh -c 'trap "" XFSZ; ulimit -f 256; exec "$0" --simulate --duration 3 -q --log "$1" >"$1.out"' \
    "${exe[petmoco-track]}" "$dir/track_fill"
  if ! grep -q "^stopped at .*: log write failed" "$dir/track_fill.out"; then
    echo "FAIL track.log_fills: the run did not stop on the failed log"
    cat "$dir/track_fill.out"
    failures=$((failures + 1))
  elif awk -F, '/log write failed$/ { stopped = 1 } stopped && /,speedl,/ { bad = 1 } END { exit !bad }' \
      "$dir/track_fill/ur5.csv"; then
    echo "FAIL track.log_fills: speedl after the log stop"
    failures=$((failures + 1))
  else
    echo "ok   track.log_fills: $(grep '^stopped at' "$dir/track_fill.out")"
  fi
fi
if [ -n "${exe[petmoco-ursim]:-}" ]; then
  expect_fail ursim.stdout sh -c '"$0" --rt-port 0 --dashboard-port 0 --duration-s 0.2 -q >/dev/full' \
    "${exe[petmoco-ursim]}"
fi
if [ -n "${exe[petmoco-vboard]:-}" ]; then
  expect_fail vboard.stdout sh -c '"$0" --model ref --port 0 --duration 0.2 >/dev/full' \
    "${exe[petmoco-vboard]}"
  expect_fail vboard.pcap "${exe[petmoco-vboard]}" --model ref --port 0 --duration 0.2 -w /dev/full
fi
if [ -n "${exe[petmoco-encdemo]:-}" ]; then
  expect_fail encdemo.stdout sh -c '"$0" --seconds 0.05 >/dev/full' "${exe[petmoco-encdemo]}"
  expect_fail encdemo.csv sh -c '"$0" --seconds 0.05 --csv /dev/full >/dev/null' "${exe[petmoco-encdemo]}"
fi
if [ -n "${exe[petmoco-experiment]:-}" ]; then
  expect_fail experiment.stdout sh -c '"$0" ramp --duration 1 --no-plots -q --out "$1" >/dev/full' \
    "${exe[petmoco-experiment]}" "$dir/experiment"
fi
if [ -n "${exe[petmoco-ursim]:-}" ]; then
  # The robot clients against a simulated UR5 (and a UR3 for the replay).
  "${exe[petmoco-ursim]}" --robot ur3 --rt-port 0 --dashboard-port 0 --duration-s 30 -q \
    >"$dir/ursim.out" 2>&1 &
  us=$!
  trap 'kill $us 2>/dev/null' EXIT
  for _ in $(seq 50); do grep -q "^petmoco-ursim: rt" "$dir/ursim.out" && break; sleep 0.1; done
  rport=$(sed -n 's/^petmoco-ursim: rt 127\.0\.0\.1:\([0-9]*\).*/\1/p' "$dir/ursim.out" | head -1)
  if [ -n "${exe[petmoco-ur]:-}" ]; then
    expect_fail ur.stdout sh -c '"$0" status --host 127.0.0.1 --port "$1" -f -n 3 >/dev/full' \
      "${exe[petmoco-ur]}" "$rport"
  fi
  if [ -n "${exe[petmoco-replay]:-}" ]; then
    mkdir -p "$dir/replay_log"
    ln -sf /dev/full "$dir/replay_log/replay.csv"
    expect_fail replay.log "${exe[petmoco-replay]}" --robot 127.0.0.1 --robot-port "$rport" \
      --duration 0.5 --yes -q --log "$dir/replay_log"
  fi
fi
echo "$failures failure(s)"
[ "$failures" = 0 ]
