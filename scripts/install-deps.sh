#!/usr/bin/env bash
# Installs what bdem needs on Debian 12 (run as root, or with sudo present).
# The single source of setup truth: .ci/run and the README's commands call it.
set -euo pipefail
packages=(build-essential cmake libeigen3-dev libcgal-dev libbenchmark-dev
          nlohmann-json3-dev libomp-dev gnuplot-nox python3 python3-vtk9 xvfb
          clang-14 libclang-rt-14-dev)
# clang-14 and libclang-rt-14-dev (libclang_rt.fuzzer, the clang sanitizer
# runtimes: only recommended by clang-14) are for scripts/fuzz.sh.
# `install-deps.sh lammps` adds what lmp_bdem needs (scripts/test-lammps.sh).
if [ "${1:-}" = lammps ]; then
  packages+=(lammps liblammps-dev libfmt-dev libopenmpi-dev openmpi-bin)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
