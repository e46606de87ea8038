#!/usr/bin/env bash
# Installs LAMMPS and MPI (Debian) and builds lmp_bdem with its tools in
# build/lammps (BDEM_BUILD_LAMMPS; docs/LAMMPS.md). Prints the build folder.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh lammps >&2
build=build/lammps
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DBDEM_BUILD_LAMMPS=ON \
  -DBDEM_BUILD_EXAMPLES=OFF -DBDEM_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build "$build" -j "$(nproc)" --target lmp_bdem lammps_cpm_deck lammps_concrete lammps_summary >&2
echo "$build"
