#!/usr/bin/env bash
# Installs the Debian packages chuteflow builds and tests with (skipped when all are
# present): xz-utils for scripts/park.sh, lammps for the export to LAMMPS and back
# (tests/test_lammps.cpp).
set -euo pipefail
packages=(g++ cmake make pkg-config libtomlplusplus-dev libcli11-dev libfmt-dev libgtest-dev
          libbenchmark-dev libgsl-dev libhdf5-dev clang libclang-rt-14-dev
          libopenmpi-dev openmpi-bin xz-utils python3-matplotlib python3-numpy python3-scipy lammps)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -q "${missing[@]}"
fi
