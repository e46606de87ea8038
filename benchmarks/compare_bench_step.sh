#!/usr/bin/env bash
# Whole-step time of this tree's engine against an earlier commit's on the
# same sample (docs/archive/PERFORMANCE-history-2026-12-22.md, section
# 2.9): bench_step of both, run alternately ROUNDS times, each pinned to
# the same core (PIN, default `taskset -c 0`: this VM's two cores do not
# always run at the same speed, section 2.8); printed: each run's us per
# step, the medians and their ratio.
# Usage: benchmarks/compare_bench_step.sh OLD_COMMIT ROUNDS [bench_step arguments...]
#   e.g. benchmarks/compare_bench_step.sh d3d58cf 4 --scale 3.12 --steps 20 --repeat 3 --threads 1
set -euo pipefail
cd "$(dirname "$0")/.."
old=${1:?usage: compare_bench_step.sh OLD_COMMIT ROUNDS [bench_step arguments...]}
rounds=${2:?usage: compare_bench_step.sh OLD_COMMIT ROUNDS [bench_step arguments...]}
shift 2
pin=${PIN:-taskset -c 0}
work=${WORK:-out/bench_step_versions}
mkdir -p "$work" out/packing-cache

# The earlier engine's bench_step, built from a worktree of its commit.
source benchmarks/build_versions.sh
build_at_commit "$old" "$work/src-$old" "$work/build-$old" bench_step -DBDEM_BUILD_EXAMPLES=OFF
build_here bench_step

old_bin="$work/build-$old/benchmarks/bench_step"
new_bin=build/release/benchmarks/bench_step
log="$work/runs.txt"
: > "$log"
for r in $(seq "$rounds"); do
  for which in old new; do
    bin=$old_bin
    [ "$which" = new ] && bin=$new_bin
    # (the same cached packing for both: --packing-cache)
    us=$($pin "$bin" --packing-cache out/packing-cache "$@" 2>&1 | grep '^particles' |
         sed 's/.* us_per_step \([0-9.]*\) .*/\1/')
    echo "round $r $which $us" | tee -a "$log"
  done
done
python3 - "$log" "$old" <<'PY'
import statistics, sys
rows = [l.split() for l in open(sys.argv[1])]
med = {w: statistics.median(float(r[3]) for r in rows if r[2] == w) for w in ("old", "new")}
print(f"median us per step: {sys.argv[2]} {med['old']:.1f}, this tree {med['new']:.1f}, "
      f"ratio {med['old'] / med['new']:.3f}")
PY
