#!/usr/bin/env bash
# The two-thread speed-up against the faster core (docs/PERFORMANCE.md,
# section 2): this VM's two cores do not always run at the same speed,
# and an unpinned one-thread run that lands on the slower one makes any
# team look good. Each round runs one thread pinned to cpu0, one pinned to
# cpu1, then the team pinned one thread a core; the speed-up of a round is
# the faster one-thread time over the team's. Printed: per engine, the
# medians and each round's speed-up.
# Usage: benchmarks/fair_speedup.sh ROUNDS [BENCH_STEP...] [-- bench_step arguments]
#   (default engine: build/release/benchmarks/bench_step; default arguments:
#   the default cyclic sample, --steps 500)
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:?usage: fair_speedup.sh ROUNDS [BENCH_STEP...] [-- bench_step arguments]}
shift
bins=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do bins+=("$1"); shift; done
[ "${1:-}" = "--" ] && shift
[ ${#bins[@]} -eq 0 ] && bins=(build/release/benchmarks/bench_step)
args=("$@")
[ ${#args[@]} -eq 0 ] && args=(--packing examples/data/default_packing.txt --steps 500)
us_per_step() { sed -n 's/^particles.* us_per_step \([0-9.]*\) .*/\1/p'; }
for r in $(seq "$rounds"); do
  for b in "${bins[@]}"; do
    c0=$(taskset -c 0 "$b" "${args[@]}" --threads 1 2>&1 | us_per_step)
    c1=$(taskset -c 1 "$b" "${args[@]}" --threads 1 2>&1 | us_per_step)
    t2=$(OMP_PLACES=cores OMP_PROC_BIND=close "$b" "${args[@]}" --threads 2 2>&1 | us_per_step)
    echo "$b $c0 $c1 $t2"
  done
done | python3 -c '
import sys, statistics as st, collections
runs = collections.defaultdict(list)
for line in sys.stdin:
    f = line.split()
    runs[f[0]].append(tuple(map(float, f[1:4])))
for b, v in runs.items():
    s = [min(c0, c1) / t2 for c0, c1, t2 in v]
    print("%s: one thread cpu0 %.1f cpu1 %.1f us, team %.1f us; speed-up against the faster core %.3f (rounds %s)"
          % (b, st.median(x[0] for x in v), st.median(x[1] for x in v), st.median(x[2] for x in v),
             st.median(s), " ".join("%.2f" % x for x in s)))
'
