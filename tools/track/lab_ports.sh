# SPDX-License-Identifier: MIT
# Sourced by the petmoco-track test scripts (e2e_test.sh, stop_test.sh, rtde_test.sh): the ports
# that petmoco-vboard and petmoco-ursim, started with `--port 0` / `--rt-port 0`, print when ready.

# ursim_ports FILE: sets rport (the real-time port) and dport (the RTDE port, empty when ursim
# serves none) from petmoco-ursim's ready line in FILE.
ursim_ports() {
  rport=$(sed -n 's/^petmoco-ursim: rt 127\.0\.0\.1:\([0-9]*\).*/\1/p' "$1" | head -1)
  dport=$(sed -n 's/^petmoco-ursim: rt .* rtde 127\.0\.0\.1:\([0-9]*\).*/\1/p' "$1" | head -1)
}

# lab_ports DIR: waits up to 5 s for both ready lines (DIR/vboard.out, DIR/ursim.out), then sets
# bport (the board's UDP port), rport and dport; fails, printing both outputs, when the board's or
# the real-time port is missing.
lab_ports() {
  for _ in $(seq 50); do
    grep -q "listening on" "$1/vboard.out" && grep -q "^petmoco-ursim: rt" "$1/ursim.out" && break
    sleep 0.1
  done
  bport=$(sed -n 's/.*listening on 127\.0\.0\.1:\([0-9]*\).*/\1/p' "$1/vboard.out" | head -1)
  ursim_ports "$1/ursim.out"
  [ -n "$bport" ] && [ -n "$rport" ] || { cat "$1/vboard.out" "$1/ursim.out"; return 1; }
}
