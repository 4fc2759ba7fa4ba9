#!/usr/bin/env bash
# The trusted base of `cfcert check` (docs/certificate.md, "What is
# trusted"): every source file of the checker's CMake targets (cfcert_checker
# and cfcert_core) and every project header they include, with line counts,
# as the compiler's dependency scan finds them. --check: fail if any of them
# lies under engine/, io/ or cli/ (search or I/O code in the checker).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
# The sources of a target, as CMakeLists.txt lists them.
sources_of() { awk -v t="add_library($1" '$0 == t {on = 1; next} on && /^\)/ {on = 0} on {print $1}' CMakeLists.txt; }
sources=$( { sources_of cfcert_core; sources_of cfcert_checker; } | sort -u)
[ -n "$sources" ] || { echo "trusted-base: no sources found for cfcert_core and cfcert_checker" >&2; exit 1; }
files=$(for f in $sources; do
  g++ -std=c++17 -MM -Iinclude -isystem /usr/include/eigen3 "$f" | tr ' \\' '\n\n' | grep -E '^(include|src)/' || true
done | sort -u)
if [ "${1:-}" = --check ]; then
  bad=$(printf '%s\n' "$files" | grep -E '^(include/cfcert|src)/(engine|io|cli)/' || true)
  if [ -n "$bad" ]; then
    echo "trusted-base: the checker depends on search or I/O code:"; printf '  %s\n' $bad; exit 1
  fi
  echo "trusted-base: $(printf '%s\n' "$files" | wc -l) files, none under engine/, io/ or cli/"
  echo "1 passed, 0 failed"
  exit 0
fi
echo "The trusted base of cfcert check: the checker (cfcert_checker) and the numbers, models and"
echo "principles it links (cfcert_core), with the project headers they include."
echo "Besides: CGAL (Interval_nt, Gmpq), GMP, MPFR and the C++ standard library."
echo
wc -l $files | sed 's/^ *//' | awk '{printf "%7s  %s\n", $1, $2}'
