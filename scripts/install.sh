#!/usr/bin/env bash
# Installs every Debian package plnav needs (Debian 12), then configures and builds plnav in
# build/. Run as root or with sudo available. Usage: scripts/install.sh
set -euo pipefail
cd "$(dirname "$0")/.."
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
PACKAGES=(
  build-essential cmake ninja-build pkg-config clang-format
  libeigen3-dev libceres-dev libgeographiclib-dev libyaml-cpp-dev libcli11-dev
  nlohmann-json3-dev libfmt-dev libgtest-dev libgmock-dev libbenchmark-dev
  rtklib bc
)
$SUDO apt-get update
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${PACKAGES[@]}"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_UNITY_BUILD=OFF
cmake --build build -j"$(nproc)" --target plnav
echo "plnav built: build/plnav"
