#!/usr/bin/env bash
# The test suite under AddressSanitizer and UndefinedBehaviorSanitizer
# (CMake option CFCERT_SANITIZE), in build-sanitize/. Every unit test runs
# except grid_test, the slowest (about 2 minutes in a release build, several
# times that under the sanitizers); the command-line, report and proofs
# tests run against the sanitized binary. docs/testing.md lists the subset.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup-deps.sh"
build="$root/build-sanitize"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCFCERT_SANITIZE=ON -DCFCERT_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j"$(nproc)" >/dev/null
cd "$build"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --output-on-failure -j"$(nproc)" -E '^grid_test$'
