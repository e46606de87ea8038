#!/usr/bin/env bash
# The figures of docs/PERFORMANCE.md: STREAM triad bandwidth (1 and 2
# threads) and whole-step throughput of bonded concrete cylinders from
# 1e4 to 1e6 particles plus the default cyclic sample, on 1 and 2 threads,
# interleaved repeat by repeat so that 1- and 2-thread runs of a size see
# the same machine.
# Usage: benchmarks/run_performance.sh [OUT.csv] [--quick]
#   --quick  skips the 1e6-particle cylinder (its packing takes ~2 min)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/performance.csv}
quick=${2:-}
cmake --preset release > /dev/null
cmake --build --preset release -j "$(nproc)" --target bench_step bench_bond_kernels > /dev/null
mkdir -p "$(dirname "$out")" out/packing-cache
bin=build/release/benchmarks

echo "# $(date -u +%FT%TZ) $(uname -m) $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores" | tee "$out.log"
# Triad bandwidth only (the bond kernels are docs/BOND-LAWS.md's).
"$bin/bench_bond_kernels" --benchmark_filter='StreamTriad' --benchmark_repetitions=3 \
    --benchmark_report_aggregates_only=true 2>&1 | grep -E "StreamTriad|bytes" | tee -a "$out.log"

echo "case,particles,bonds,threads,us_per_step,ns_per_particle_step,particle_steps_per_s,bond_updates_per_s,cpu_us_per_step" > "$out"
speedups=${out%.csv}-speedups.csv
echo "case,what,median_of_round_ratios,min_ratio,max_ratio" > "$speedups"
# Each case: one process times 1 and 2 threads in alternating repeats
# (bench_step --threads 1,2), so both see the same machine; the speed-up is
# the median of the per-repeat ratios.
run() {  # case, extra bench_step arguments...
  local name=$1; shift
  lines=$("$bin/bench_step" --packing-cache out/packing-cache --repeat 15 --threads 1,2 "$@" 2>&1 | grep -E '^(particles|speedup)')
  echo "$lines" | sed "s/^/$name /" | tee -a "$out.log"
  echo "$lines" | grep '^particles' | awk -v c="$name" '{print c","$2","$4","$6","$8","$10","$14","$16","$18}' >> "$out"
  echo "$lines" | grep '^speedup' | awk -v c="$name" '{print c",speedup,"$7","$9","$11}' >> "$speedups"
}
run default --packing examples/data/default_packing.txt --steps 500
run 1e4 --scale 1.45 --steps 200
run 1e5 --scale 3.12 --steps 20
# Locality: a particle order with no spatial meaning, then sorted along a
# Hilbert curve at set-up (the engine's default) against left as it is.
run 1e5-shuffled-hilbert --scale 3.12 --steps 20 --shuffle
run 1e5-shuffled-unsorted --scale 3.12 --steps 20 --shuffle --no-reorder
[ "$quick" = "--quick" ] || run 1e6 --scale 6.72 --steps 3 --warmup 2 --repeat 9
echo "wrote $out and $speedups"
