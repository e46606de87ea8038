#!/usr/bin/env bash
# bdem's bond laws inside LAMMPS (docs/LAMMPS.md): install LAMMPS and MPI,
# build lmp_bdem and lammps_cpm_deck (BDEM_BUILD_LAMMPS), run the tests
# labelled lammps: LAMMPS with bdem's law under mpirun -np 2 against bdem's
# own curve of the same set-up.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh lammps
build=build/lammps
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DBDEM_BUILD_LAMMPS=ON \
  -DBDEM_BUILD_EXAMPLES=OFF -DBDEM_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build "$build" -j "$(nproc)" --target lmp_bdem lammps_cpm_deck
ctest --test-dir "$build" -L lammps --output-on-failure "$@"
