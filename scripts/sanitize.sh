#!/usr/bin/env bash
# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer (the
# debug preset). Whole compression tests (label "long") and the header and
# install checks (done in the Release run) are left out.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset debug > /dev/null
cmake --build --preset debug -j "$(nproc)"
ctest --preset debug -j "$(nproc)" -LE "header|install|long" "$@"
