#!/usr/bin/env bash
# Representative-size runs (docs/RESULTS.md, "Sample size"): the shipped,
# calibrated parameters on a generated cylinder of another size, one run
# per seed, monotonic and/or cyclic, one after the other.
#   scripts/size_runs.sh DIAMETER HEIGHT "SEEDS" [monotonic|cyclic|both] [OUT]
#   e.g. scripts/size_runs.sh 0.075 0.15 "1 2 3" both out/size
# Writes OUT/<kind>_<D>x<H>_s<seed>/ (summary.json, curve.csv, cycles.csv;
# no VTK) with the drivers of build/release (built by scripts/run-main.sh or
# scripts/test.sh). Sizes in m. 75 x 150 mm: about 22,000 particles; the
# paper's 100 x 200 mm preset (about 1e5): use the drivers' --preset paper.
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 3 ] || { sed -n 2,11p "$0"; exit 2; }
diameter=$1 height=$2 seeds=$3 kinds=${4:-both} out=${5:-out/size}
[ "$kinds" = both ] && kinds="monotonic cyclic"
mkdir -p "$out"
for kind in $kinds; do
  for seed in $seeds; do
    name="${kind}_${diameter}x${height}_s${seed}"
    python3 - "examples/configs/${kind}_default.json" "$out/$name.json" "$seed" "$diameter" "$height" <<'PY'
import json, sys
src, dst, seed, d, h = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5])
c = json.load(open(src))
c["packing"] = {"preset": "default", "seed": seed, "diameter": d, "height": h}
c["run"]["vtk"] = False
json.dump(c, open(dst, "w"), indent=2)
PY
    echo "== $name"
    build/release/examples/${kind}_compression --config "$out/$name.json" --out "$out/$name" --threads 1 |
      tr '\r' '\n' | grep -v '^step ' | tail -n 3
  done
done
