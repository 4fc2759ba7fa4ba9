#!/usr/bin/env bash
# The test suite under AddressSanitizer and UndefinedBehaviorSanitizer, in
# the sanitized build (scripts/sanitized-build.sh). Every test runs except
# grid_test and all_time_test, the two slowest (2 minutes and 35 s in a
# release build, 4 to 6 times that here); the grid and for-all-time engines
# and the grid checker still run under the sanitizers in soundness_test,
# checker_test, cli_test and proofs_test (docs/testing.md). formula_models_test
# (every bundled spec, twice, about 15 minutes here) runs on two specs only.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/sanitized-build.sh" cfcert cfcert_tests checker_standalone
cd "$root/build-sanitize"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# figures_current and benchmarks_doc check documents, not memory: they run
# in the release build (a clang build may print a figure's last digit
# otherwise).
ctest --output-on-failure -j"$(nproc)" -E '^(grid_test|all_time_test|cli_test|report_test|figures_current|benchmarks_doc|formula_models_test)$'
CFCERT="$root/build-sanitize/cfcert" SPECS="$root/specs" /usr/bin/python3 "$root/tests/formula_models_test.py" krauss idm
