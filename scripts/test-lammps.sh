#!/usr/bin/env bash
# bdem's bond laws inside LAMMPS (docs/LAMMPS.md): install LAMMPS and MPI,
# build lmp_bdem and its tools (scripts/build-lammps.sh), run the tests
# labelled lammps: LAMMPS with bdem's law under mpirun -np 2 against bdem's
# own curve of the same set-up.
set -euo pipefail
cd "$(dirname "$0")/.."
build=$(scripts/build-lammps.sh)
ctest --test-dir "$build" -L lammps --output-on-failure "$@"
