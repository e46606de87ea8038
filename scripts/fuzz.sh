#!/usr/bin/env bash
# Fuzzes every reader of user input with libFuzzer (clang, AddressSanitizer
# + UndefinedBehaviorSanitizer): fuzz_packing_text, fuzz_protocol_text,
# fuzz_json_config, fuzz_checkpoint (fuzz/). Each runs for SECONDS (default 30) from the
# seed corpus in fuzz/corpus/<target>/ (kept read-only; new inputs go to
# build/fuzz/corpus/<target>/). Exits non-zero if any target crashes;
# the crashing input is in build/fuzz/crashes/ (replay it with
# build/fuzz/fuzz/<target> FILE, then fix the reader and add a test).
# Usage: scripts/fuzz.sh [SECONDS] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(fuzz_packing_text fuzz_protocol_text fuzz_json_config fuzz_checkpoint)
scripts/install-deps.sh
clang=$(command -v clang++ || command -v clang++-14 || true)
if [ -z "$clang" ]; then echo "fuzz.sh: clang++ not found (scripts/install-deps.sh installs it)" >&2; exit 1; fi
build=build/fuzz
cmake -S . -B "$build" -DCMAKE_CXX_COMPILER="$clang" -DCMAKE_BUILD_TYPE=Debug \
      -DBDEM_BUILD_FUZZERS=ON -DBDEM_BUILD_TESTS=OFF -DBDEM_BUILD_EXAMPLES=OFF \
      -DBDEM_BUILD_BENCHMARKS=OFF -DBDEM_USE_CGAL=OFF -DBDEM_USE_OPENMP=OFF > /dev/null
cmake --build "$build" -j "$(nproc)" --target "${targets[@]}"
mkdir -p "$build/crashes"
failed=()
for t in "${targets[@]}"; do
  seeds=fuzz/corpus/${t#fuzz_}
  work=$build/corpus/${t#fuzz_}
  mkdir -p "$work"
  echo "== $t: ${seconds} s from $seeds"
  # -timeout: one input taking 10 s is a hang; -rss_limit_mb: a reader that
  # allocates from a size in the file is a crash too.
  dict=()
  [ -f "fuzz/dict/${t#fuzz_}.dict" ] && dict=(-dict="fuzz/dict/${t#fuzz_}.dict")
  if ! "$build/fuzz/$t" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
        -max_len=8192 "${dict[@]}" -print_final_stats=1 \
        -artifact_prefix="$build/crashes/$t-" "$work" "$seeds" 2> "$build/$t.log"; then
    tail -n 60 "$build/$t.log" >&2
    failed+=("$t")
  else
    grep -E "^(stat::number_of_executed_units|stat::peak_rss_mb)|^Done" "$build/$t.log" | tail -n 3 || true
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: crash in ${failed[*]}; inputs in $build/crashes/" >&2
  exit 1
fi
echo "fuzz.sh: no crash in ${targets[*]} (${seconds} s each)"
