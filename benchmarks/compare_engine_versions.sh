#!/usr/bin/env bash
# End-to-end speed of the default cyclic example against an earlier commit
# (docs/PERFORMANCE.md, "Against the first engine"): both drivers run the
# same parameter file (this tree's examples/configs/cyclic_default.json,
# VTK off) on one thread for SECONDS each, alternately, ROUNDS times;
# printed: steps per CPU-second of each run, the median ratio, and the
# largest relative difference of the curve.csv rows both runs wrote.
# Usage: benchmarks/compare_engine_versions.sh [OLD_COMMIT] [SECONDS] [ROUNDS]
#   OLD_COMMIT defaults to 169191d, the last commit before the performance work.
set -euo pipefail
cd "$(dirname "$0")/.."
old=${1:-169191d}
seconds=${2:-40}
rounds=${3:-3}
work=${WORK:-out/engine_versions}
mkdir -p "$work"
root=$(pwd)

# The earlier engine, built from a worktree of its commit.
source benchmarks/build_versions.sh
build_at_commit "$old" "$work/old-src" "$work/old-build" cyclic_compression -DBDEM_BUILD_BENCHMARKS=OFF
build_here cyclic_compression

python3 - "$root" "$work/config.json" <<'PY'
import json, sys
root, out = sys.argv[1], sys.argv[2]
c = json.load(open(f"{root}/examples/configs/cyclic_default.json"))
c["run"]["vtk"] = False
c["packing"]["file"] = f"{root}/examples/data/default_packing.txt"
# Keys added after the old engine (its driver refuses unknown keys): both
# engines run without them.
c.get("model", {}).pop("caps", None)
json.dump(c, open(out, "w"), indent=1)
PY

# Both on the same core (PIN, default CPU 0): on a VM the two cores' speeds
# differ by up to 1.3-1.5x for minutes at a time
# (docs/archive/PERFORMANCE-history-2026-12-22.md, 2.8),
# which would otherwise decide the ratio of a round. PIN= (empty) unpins.
pin=${PIN-taskset -c 0}
command -v taskset > /dev/null || pin=
declare -A bin=([old]="$work/old-build/examples/cyclic_compression" [new]=build/release/examples/cyclic_compression)
: > "$work/rates.txt"
for r in $(seq "$rounds"); do
  for v in old new; do
    rm -rf "$work/run-$v"
    /usr/bin/time -f "%U" -o "$work/cpu-$v" $pin timeout -s INT "$seconds" "${bin[$v]}" \
        --config "$work/config.json" --out "$work/run-$v" --threads 1 > "$work/log-$v" 2>&1 || true
    steps=$(tr '\r' '\n' < "$work/log-$v" | grep -E '^(interrupted|done):' | awk '{print $2}')
    cpu=$(tail -1 "$work/cpu-$v")
    echo "$v $steps $cpu" | tee -a "$work/rates.txt"
  done
done

python3 - "$work" <<'PY'
import csv, os, statistics, sys
work = sys.argv[1]
rates = {"old": [], "new": []}
for line in open(f"{work}/rates.txt"):
    v, steps, cpu = line.split()
    rates[v].append(int(steps) / float(cpu))
for v in ("old", "new"):
    print(f"{v}: steps per CPU-second {', '.join(f'{x:.0f}' for x in rates[v])} (median {statistics.median(rates[v]):.0f})")
print(f"ratio new/old (medians): {statistics.median(rates['new']) / statistics.median(rates['old']):.2f}")
def rows(v):
    for d in (f"{work}/run-{v}", f"{work}/run-{v}/in_progress"):
        if os.path.exists(f"{d}/curve.csv"):
            return {r["step"]: r for r in csv.DictReader(open(f"{d}/curve.csv"))}
    return {}
a, b = rows("old"), rows("new")
common = sorted(set(a) & set(b), key=int)
worst = 0.0
for s in common:
    for k in ("strain", "stress", "lateral_strain"):
        x, y = float(a[s][k]), float(b[s][k])
        worst = max(worst, abs(x - y) / max(abs(x), abs(y), 1e-300))
print(f"curve rows compared: {len(common)} (to step {common[-1] if common else 0}), "
      f"largest relative difference in strain/stress/lateral strain: {worst:.3g}")
PY
