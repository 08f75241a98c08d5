#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Install the Debian packages petmoco needs (as root, apt-get), skipping apt when all are present.
set -euo pipefail
packages=(
  g++ cmake ninja-build pkg-config ccache git
  verilator yosys
  libeigen3-dev libgtest-dev libgmock-dev libbenchmark-dev libpcap-dev libcli11-dev
  python3-matplotlib python3-numpy
  tshark
  clang-format clang-tidy
  clang libclang-rt-14-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "petmoco: installing Debian packages: ${missing[*]}"
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
