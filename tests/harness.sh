# The end-to-end tests' harness, sourced by cli_test.sh and hostile_test.sh:
# a scratch folder ($work), the counts, and expect / has.
set -u
: "${CFCERT:?path to the cfcert binary}" "${SPECS:?path to specs/}"
work=$(mktemp -d)
ROOT_DIR="$SPECS/.."
trap 'rm -rf "$work"' EXIT
passed=0 failed=0
ok() { passed=$((passed + 1)); }
bad() { failed=$((failed + 1)); echo "FAIL: $*"; }
# expect CODE DESCRIPTION -- COMMAND...: runs it, saving stdout/stderr.
expect() {
  local want=$1 what=$2; shift 3
  "$@" >"$work/out" 2>"$work/err"
  local got=$?
  if [ "$got" -eq "$want" ]; then ok; else bad "$what: exit $got, expected $want"; cat "$work/err"; fi
}
has() { if grep -q -- "$2" "$1"; then ok; else bad "$1 lacks '$2'"; fi; }
