#!/usr/bin/env bash
# run_comparison.sh: the bdem/YADE comparison of docs/PEERS.md, sequentially
# (never two codes at once: the machine has 2 cores).
#
#   run_comparison.sh curve  PACKING OUT [ARGS...]
#       full curves on 1 thread: bdem, then YADE with avoidGranularRatcheting
#       0 (bdem's kinematics) and 1 (YADE's default), all with bdem's time
#       step; ARGS go to both codes (e.g. --strain-rate 2.5).
#   run_comparison.sh timing PACKING OUT STEPS REPEATS THREADS...
#       throughput on the first STEPS steps (the elastic window), for each
#       thread count, REPEATS times, bdem and YADE alternating.
#
# Outputs: OUT/<code>-<variant>-j<threads>[-r<repeat>]/curve.csv, timing.csv,
# a .log per run, and OUT/versions.txt. Environment: BDEM (the driver, default
# build-peers/benchmarks/peers/bdem_cpm_compression), YADE (default yade);
# timing only: BDEM_ARGS (more driver options, e.g. --reorder 1), SKIP_YADE=1
# (bdem runs only).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
BDEM="${BDEM:-$root/build-peers/benchmarks/peers/bdem_cpm_compression}"
YADE="${YADE:-yade}"
SCRIPT="$here/yade_cpm_compression.py"

mode="${1:?usage: run_comparison.sh curve|timing PACKING OUT ...}"
packing="${2:?packing file}"
out="${3:?output folder}"
shift 3
mkdir -p "$out"

{
  echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "bdem: $(git -C "$root" rev-parse --short HEAD) ($(git -C "$root" status --porcelain -- include | wc -l) uncommitted engine files)"
  echo "compiler: $(c++ --version | head -1)"
  echo "yade: $(dpkg-query -W -f='${Package} ${Version}' yade 2>/dev/null || echo unknown)"
  echo "cpu: $(lscpu | sed -n 's/^Model name: *//p') ($(nproc) cores)"
  echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
} >> "$out/versions.txt"

dt_of() { grep '^# dt ' "$1/curve.csv" | awk '{print $3}'; }

run_bdem() {  # dir threads args...
  local dir="$1" threads="$2"
  shift 2
  "$BDEM" --packing "$packing" --out "$dir" --threads "$threads" "$@" > "$dir.log" 2>&1
  tail -2 "$dir.log"
}
run_yade() {  # dir threads agr dt args...
  local dir="$1" threads="$2" agr="$3" dt="$4"
  shift 4
  "$YADE" -n -j"$threads" -x "$SCRIPT" --packing "$packing" --out "$dir" --dt "$dt" \
    --avoid-granular-ratcheting "$agr" "$@" > "$dir.log" 2>&1
  grep '^yade:' "$dir.log" | tail -2
}

case "$mode" in
  curve)
    run_bdem "$out/bdem-j1" 1 "$@"
    dt="$(dt_of "$out/bdem-j1")"
    run_yade "$out/yade-agr0-j1" 1 0 "$dt" "$@"
    run_yade "$out/yade-agr1-j1" 1 1 "$dt" "$@"
    python3 "$here/compare.py" --plot "$out/curves.png" \
      "YADE 2023.02a (avoidGranularRatcheting 0)=$out/yade-agr0-j1" \
      "YADE 2023.02a (default, avoidGranularRatcheting 1)=$out/yade-agr1-j1" \
      "bdem CpmBond=$out/bdem-j1" | tee "$out/compare.md"
    ;;
  timing)
    steps="${1:?steps}"
    repeats="${2:?repeats}"
    shift 2
    # bdem's time step, from a one-step run.
    run_bdem "$out/dt-probe" 1 --max-steps 1 > /dev/null
    dt="$(dt_of "$out/dt-probe")"
    for r in $(seq 1 "$repeats"); do
      for t in "$@"; do
        # shellcheck disable=SC2086
        run_bdem "$out/bdem-j$t-r$r" "$t" --dt "$dt" --max-steps "$steps" --output-every 100 ${BDEM_ARGS:-}
        [ -n "${SKIP_YADE:-}" ] && continue
        run_yade "$out/yade-agr1-j$t-r$r" "$t" 1 "$dt" --max-steps "$steps" --output-every 100 --count-damaged 0
      done
    done
    ;;
  *)
    echo "run_comparison.sh: unknown mode '$mode' (curve or timing)" >&2
    exit 2
    ;;
esac
