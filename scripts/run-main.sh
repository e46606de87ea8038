#!/usr/bin/env bash
# The README's main job: install dependencies, build the examples (Release)
# and run the default cyclic compression test into out/cyclic.
# Extra arguments go to cyclic_compression (e.g. --threads 2, --config F).
# One thread by default: on this small sample a second thread gains little
# (docs/PERFORMANCE.md) and loses much when other jobs share the cores.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset release > /dev/null
cmake --build --preset release -j "$(nproc)" --target cyclic_compression
build/release/examples/cyclic_compression --out out/cyclic --threads 1 "$@"
