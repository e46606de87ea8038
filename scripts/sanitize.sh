#!/usr/bin/env bash
# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer (the
# sanitize preset: the debug preset's sanitizers, -O1, line tables only,
# which keeps file:line in reports at two thirds of the compile time;
# build/sanitize). Whole compression tests (label "long") and the
# header and install checks (done in the Release run) are left out; so is
# any label matched by BDEM_SANITIZE_EXCLUDE (a regex). BDEM_SANITIZE_TESTS
# keeps only the tests whose names match it, BDEM_SANITIZE_SKIP drops those
# whose names match it (regexes; .ci/run skips the slowest to fit its time
# budget). Only the test executables that will run are
# built (no examples, no benchmarks). Extra arguments go to ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
exclude="header|install|long${BDEM_SANITIZE_EXCLUDE:+|$BDEM_SANITIZE_EXCLUDE}"
jobs=$(nproc)
cmake --preset sanitize > /dev/null
# The tests to run, by name (each tests/test_*.cpp is a target of that name).
select=(-LE "$exclude")
[ -n "${BDEM_SANITIZE_TESTS:-}" ] && select+=(-R "$BDEM_SANITIZE_TESTS")
[ -n "${BDEM_SANITIZE_SKIP:-}" ] && select+=(-E "$BDEM_SANITIZE_SKIP")
mapfile -t targets < <(ctest --preset sanitize -N "${select[@]}" | sed -n 's/^ *Test *#[0-9]*: *\(test_[A-Za-z0-9_]*\)$/\1/p')
if [ ${#targets[@]} -eq 0 ]; then echo "sanitize.sh: no tests selected" >&2; exit 1; fi
echo "sanitize.sh: building ${#targets[@]} tests with ASan + UBSan"
cmake --build --preset sanitize -j "$jobs" --target "${targets[@]}"
UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
  ctest --preset sanitize -j "$jobs" "${select[@]}" "$@"
