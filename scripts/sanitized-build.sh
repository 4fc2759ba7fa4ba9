#!/usr/bin/env bash
# The one sanitized build that scripts/sanitize.sh and scripts/fuzz.sh
# share: clang, AddressSanitizer and UndefinedBehaviorSanitizer on every
# target, libFuzzer's instrumentation, in build-sanitize/.
# `scripts/sanitized-build.sh TARGET...` configures it and builds those.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup-deps.sh" fuzz
CXX=clang++ cmake -S "$root" -B "$root/build-sanitize" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCFCERT_FUZZ=ON \
  -DCFCERT_BUILD_BENCH=OFF >/dev/null
cmake --build "$root/build-sanitize" -j"$(nproc)" --target "$@" >/dev/null
