#!/usr/bin/env bash
# Installs every Debian 12 package agp needs to build, test and benchmark.
# Idempotent; run as root (or with sudo). Nothing else is downloaded.
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
packages=(
  build-essential cmake ninja-build pkg-config clang-format python3
  libeigen3-dev liburdfdom-dev liburdfdom-headers-dev libyaml-cpp-dev libsqlite3-dev
  libcli11-dev nlohmann-json3-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev libode-dev
  libfcl-dev libccd-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
