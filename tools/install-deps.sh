#!/usr/bin/env bash
# Installs every Debian 12 package that ember's build, tests and quick case need.
# Peers for benchmarks (LAMMPS, OpenFOAM) are installed by bench/install-peers.sh, not here.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  libgmsh-dev gmsh
  libyaml-cpp-dev libcli11-dev libfmt-dev libspdlog-dev
  libhdf5-dev libeigen3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-matplotlib python3-numpy
  clang-format clang-tidy
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
