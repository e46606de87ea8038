#!/usr/bin/env bash
# Monotonic compression of bdem's default concrete sample in LAMMPS with
# bdem's laws, under MPI (docs/LAMMPS.md):
#
#   examples/lammps/run_monotonic.sh NP OUT [CONFIG.json]
#
# converts the sample and model of CONFIG (default: the shipped
# monotonic_default.json) into OUT/sample.data and OUT/in.uniaxial (the
# end-layer strainer of docs/PEERS.md), runs them with lmp_bdem under
# `mpirun -np NP`, and writes OUT/curve.csv, OUT/crack_events.csv and
# OUT/summary.json (E, f_c, eps_c as bdem's rig computes them).
# MAX_STRAIN (default 4e-3) ends the run.
set -euo pipefail
[ $# -ge 2 ] || { sed -n '2,13p' "$0"; exit 2; }
np=$1
out=$(realpath -m "$2")
root=$(cd "$(dirname "$0")/../.." && pwd)
config=$(realpath "${3:-$root/examples/configs/monotonic_default.json}")
build="$root/$("$root/scripts/build-lammps.sh")"
tools="$build/examples/lammps"
"$tools/lammps_concrete" --config "$config" --out "$out" --max-strain "${MAX_STRAIN:-4e-3}"
extra=()
[ "$(id -u)" -eq 0 ] && extra+=(--allow-run-as-root)
(cd "$out" && mpirun "${extra[@]}" --oversubscribe -np "$np" "$tools/lmp_bdem" -in in.uniaxial \
  -log log.lammps -screen none --events crack_events.csv)
"$tools/lammps_summary" "$out/curve.csv" > "$out/summary.json"
cat "$out/summary.json"
