#!/usr/bin/env bash
# Throughput of bdem's bond law inside LAMMPS against bdem alone and
# against LAMMPS' own granular pair, on the same sample and strainer
# (docs/LAMMPS.md, "Speed").
#   benchmarks/peers/lammps_throughput.sh [OUT] [CONFIG] [MAX_STRAIN] [REPEATS]
# defaults: out/lammps_throughput, examples/configs/monotonic_default.json,
# 1e-3 (before the peak: few breakages), 3 repeats (medians are kept).
# Runs, each REPEATS times:
#   bdem       the engine on the set-up lammps_concrete writes (--bdem), 1 and 2 threads;
#   lammps     lmp_bdem with bond_style bdem/cyclic, mpirun -np 1 and 2;
#   granular   the same atoms and deck without bonds, pair_style
#              gran/hooke/history (LAMMPS' own contact pair, shear history),
#              mpirun -np 1 and 2.
# Writes OUT/throughput.csv: one row per run (wall or LAMMPS' loop time,
# the time LAMMPS gives its Bond or Pair section, interactions = bonds,
# or the granular pairs in the neighbour list at the end) and prints the
# medians. Quote them with the memory bandwidth of the machine
# (benchmarks/run_performance.sh measures it) and on a quiet machine.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
out=$(realpath -m "${1:-$root/out/lammps_throughput}")
config=$(realpath "${2:-$root/examples/configs/monotonic_default.json}")
max_strain=${3:-1e-3}
repeats=${4:-3}
build="$root/$("$root/scripts/build-lammps.sh")"
tools="$build/examples/lammps"
mpi=(mpirun --oversubscribe)
[ "$(id -u)" -eq 0 ] && mpi+=(--allow-run-as-root)
mkdir -p "$out"
csv="$out/throughput.csv"
echo "code,workers,repeat,steps,particles,interactions,loop_s,section_s" > "$csv"

"$tools/lammps_concrete" --config "$config" --out "$out/deck" --max-strain "$max_strain" > "$out/deck.log"
particles=$(awk '/ atoms$/ {print $1; exit}' "$out/deck/sample.data")
bonds=$(awk '/ bonds$/ {print $1; exit}' "$out/deck/sample.data")

# The granular deck: the same atoms, strainer and damping; the bonds and
# their style removed, LAMMPS' Hookean contact with shear history instead
# (bdem's linear contact between two spheres of the mean radius: kn = E r,
# kt = stiffness_ratio kn, its friction; no viscous damping: the deck's
# damping fix acts on every particle).
mkdir -p "$out/granular"
cp "$out/deck/sample.data" "$out/granular/"
python3 - "$out/deck/in.uniaxial" "$out/granular/in.uniaxial" "$config" <<'PY'
import json, re, sys
src, dst, config = sys.argv[1:]
contact = json.load(open(config))["model"]["contact"]
lines = open(src).read().splitlines()
radii = []
out = []
for line in lines:
    if line.startswith("pair_style") or line.startswith("pair_coeff"):
        continue
    if line.startswith("bond_style"):
        out.append("pair_style gran/hooke/history KN KT 0.0 0.0 MU 0")
        out.append("pair_coeff * *")
        out.append("delete_bonds all multi remove special")
        out.append("bond_style zero")
        out.append("bond_coeff *")
        continue
    if line.startswith("bond_coeff"):
        continue
    if line.startswith("variable bonds") or line.startswith("variable damaged") or line.startswith("variable broken"):
        out.append(line.split(" equal ")[0] + " equal 0")
        continue
    if line.startswith("compute bonds"):
        continue
    out.append(line)
text = "\n".join(out) + "\n"
# kn of a linear contact between two mean spheres (F = kn * overlap):
# E * r_mean, with the radius from the data file's diameters.
data = open(src.replace("in.uniaxial", "sample.data")).read().split("Atoms")[1].splitlines()
for row in data:
    w = row.split()
    if len(w) >= 7:
        radii.append(0.5 * float(w[5]))  # id type x y z diameter density molecule
r = sum(radii) / len(radii)
kn = contact["young"] * r
text = text.replace("KN KT", f"{kn:.17g} {contact['stiffness_ratio'] * kn:.17g}")
text = text.replace(" MU ", f" {contact['friction']:.17g} ")
open(dst, "w").write(text)
PY

loop_time() { awk '/^Loop time of/ {t=$4} END {print t}' "$1"; }
section() { awk -v s="$2" '$1 == s && $2 == "|" {t=$5} END {print t+0}' "$1"; }
neighbours() { awk '/^Total # of neighbors/ {n=$NF} END {print n+0}' "$1"; }
steps_of() { awk '/^Loop time of/ {n=$9} END {print n}' "$1"; }

for r in $(seq 1 "$repeats"); do
  for t in 1 2; do
    line=$("$tools/lammps_concrete" --config "$config" --out "$out/bdem_deck" --bdem "$out/bdem_$t" \
      --max-strain "$max_strain" --threads "$t" | grep '^bdem:')
    steps=$(echo "$line" | awk '{print $2}')
    wall=$(echo "$line" | awk '{print $5}')
    echo "bdem,$t,$r,$steps,$particles,$bonds,$wall," >> "$csv"
  done
  for np in 1 2; do
    (cd "$out/deck" && "${mpi[@]}" -np "$np" "$tools/lmp_bdem" -in in.uniaxial -log "log.$np" -screen none)
    log="$out/deck/log.$np"
    echo "lammps,$np,$r,$(steps_of "$log"),$particles,$bonds,$(loop_time "$log"),$(section "$log" Bond)" >> "$csv"
    (cd "$out/granular" && "${mpi[@]}" -np "$np" "$tools/lmp_bdem" -in in.uniaxial -log "log.$np" -screen none)
    log="$out/granular/log.$np"
    echo "granular,$np,$r,$(steps_of "$log"),$particles,$(neighbours "$log"),$(loop_time "$log"),$(section "$log" Pair)" >> "$csv"
  done
done

python3 - "$csv" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
print("| code | workers | steps | interactions | median loop [s] | particle-steps/s | interaction-steps/s (loop) | interaction-steps/s (Bond or Pair section) |")
print("|---|---|---|---|---|---|---|---|")
for code in ("bdem", "lammps", "granular"):
    for w in ("1", "2"):
        g = [r for r in rows if r["code"] == code and r["workers"] == w]
        if not g:
            continue
        loop = statistics.median(float(r["loop_s"]) for r in g)
        sec = [float(r["section_s"]) for r in g if r["section_s"]]
        steps, n, inter = int(g[0]["steps"]), int(g[0]["particles"]), int(g[0]["interactions"])
        s = f"{inter * steps / statistics.median(sec):.3g}" if sec and statistics.median(sec) > 0 else ""
        print(f"| {code} | {w} | {steps} | {inter} | {loop:.2f} | {n * steps / loop:.3g} | {inter * steps / loop:.3g} | {s} |")
PY
