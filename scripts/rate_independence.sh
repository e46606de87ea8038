#!/usr/bin/env bash
# Rate independence of the default sample (MODEL.md 3): monotonic
# compression at the default strain rate and at half of it; the peak
# stresses must agree within 3 %. Prints both and the difference, exits 1
# if they do not agree. Usage: scripts/rate_independence.sh [CONFIG] [OUT]
set -euo pipefail
cd "$(dirname "$0")/.."
config=${1:-examples/configs/monotonic_default.json}
out=${2:-out/rate_independence}
scripts/install-deps.sh
cmake --preset release > /dev/null
cmake --build --preset release -j "$(nproc)" --target monotonic_compression
rate=$(python3 -c "import json,sys; print(json.load(open('$config'))['run']['strain_rate'])")
half=$(python3 -c "print($rate / 2)")
mkdir -p "$out"
python3 - "$config" "$out/half_rate.json" "$half" <<'PY'
import json, os, sys
c = json.load(open(sys.argv[1]))
c["run"]["strain_rate"] = float(sys.argv[3])
c["run"]["vtk"] = False
base = os.path.dirname(os.path.abspath(sys.argv[1]))
f = c.get("packing", {}).get("file")
if f and not os.path.isabs(f):
    c["packing"]["file"] = os.path.join(base, f)
json.dump(c, open(sys.argv[2], "w"), indent=2)
PY
build/release/examples/monotonic_compression --config "$config" --out "$out/default_rate"
build/release/examples/monotonic_compression --config "$out/half_rate.json" --out "$out/half_rate"
python3 - "$out" "$rate" "$half" <<'PY'
import json, sys
out, rate, half = sys.argv[1], sys.argv[2], sys.argv[3]
a = json.load(open(f"{out}/default_rate/summary.json"))
b = json.load(open(f"{out}/half_rate/summary.json"))
diff = abs(a["f_c"] - b["f_c"]) / b["f_c"]
print(f"strain rate {rate}/s: f_c {a['f_c']/1e6:.3f} MPa at eps {a['eps_c']:.4e}, {a['wall_time_s']:.0f} s")
print(f"strain rate {half}/s: f_c {b['f_c']/1e6:.3f} MPa at eps {b['eps_c']:.4e}, {b['wall_time_s']:.0f} s")
print(f"peak stress difference: {100*diff:.2f} % (limit 3 %)")
sys.exit(0 if diff <= 0.03 else 1)
PY
