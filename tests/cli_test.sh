#!/usr/bin/env bash
# End-to-end checks of the cfcert command line: outputs, errors, exit codes.
set -u
: "${CFCERT:?path to the cfcert binary}" "${SPECS:?path to specs/}"
work=$(mktemp -d)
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

expect 0 "models" -- "$CFCERT" models
for m in newell ba-newell bda-newell idm idm-2013 gipps-simplified gipps krauss; do has "$work/out" "^$m:"; done
has "$work/out" "beta .*default 1.67"

expect 0 "help" -- "$CFCERT" simulate --help
has "$work/out" "leader_decel"
has "$work/out" "tau_reaction"

expect 0 "simulate a spec" -- "$CFCERT" simulate "$SPECS/ba-newell.json" --csv "$work/t.csv" --json "$work/r.json"
has "$work/out" "max_decel=18.75 m/s^2"
has "$work/t.csv" "^t,v,z,v_leader,a,phase$"
has "$work/t.csv" "equilibrium-deceleration"
[ "$(wc -l <"$work/t.csv")" -eq 60002 ] && ok || bad "csv rows: $(wc -l <"$work/t.csv")"
has "$work/r.json" '"max_decel": 18.75'
has "$work/r.json" '"alpha": "0.73"'
ls "$work" | grep -q tmp && bad "temporary file left behind" || ok

expect 0 "json to stdout" -- "$CFCERT" simulate --model newell --set z0=100 --set T=10 --json -
has "$work/out" '"peak_speed"'
has "$work/err" "peak_speed="

expect 0 "interval arithmetic" -- "$CFCERT" simulate --model gipps-simplified --set T=1 --arithmetic interval --csv "$work/i.csv"
has "$work/i.csv" "^t,v_lo,v_hi,z_lo,z_hi"

expect 0 "exact arithmetic" -- "$CFCERT" simulate --model newell --set z0=23 --set dt=0.5 --set T=1 --arithmetic exact --csv "$work/x_exact.csv"
has "$work/x_exact.csv" "^0.5,10,10,18,18,"

expect 0 "version" -- "$CFCERT" --version
has "$work/out" "^cfcert [0-9]"

# Bad input: exit 2, a message naming where and what, and nothing written.
expect 2 "unknown model" -- "$CFCERT" simulate --model nowell --csv "$work/x.csv"
has "$work/err" "--model: expected a model name"
[ -e "$work/x.csv" ] && bad "csv written on bad input" || ok
expect 2 "negative dt" -- "$CFCERT" simulate --model newell --set dt=-0.01 --csv "$work/x.csv" --json "$work/x.json"
has "$work/err" "command line: --set dt: expected a number in (0, 100] s, got -0.01"
[ -e "$work/x.csv" ] || [ -e "$work/x.json" ] && bad "files written on bad input" || ok
expect 2 "out-of-range parameter" -- "$CFCERT" simulate --model idm --set beta=0
has "$work/err" "--set beta: expected a number in (0, 100] m/s^2, got 0"
printf '{"model": "idm", "parameters": {"beta": "fast"}}' >"$work/bad.json"
expect 2 "bad spec value" -- "$CFCERT" simulate "$work/bad.json"
has "$work/err" "bad.json: /parameters/beta: expected a decimal number"
printf '{"model": "idm",\n "parameters": {"beta": 1.67,}}' >"$work/syntax.json"
expect 2 "syntax error" -- "$CFCERT" simulate "$work/syntax.json"
has "$work/err" "syntax.json:2:"
expect 2 "missing spec" -- "$CFCERT" simulate "$work/none.json"
has "$work/err" "none.json: expected a readable file"
expect 2 "spec and --model" -- "$CFCERT" simulate "$SPECS/idm.json" --model idm
expect 2 "no command" -- "$CFCERT"
expect 2 "unknown option" -- "$CFCERT" simulate --model idm --colour

# A file that cannot be written: exit 4.
expect 4 "unwritable csv" -- "$CFCERT" simulate --model newell --set T=1 --csv "$work/no/such/dir/t.csv"
has "$work/err" "cannot write"

# The model becomes undefined: exit 5, and the trace up to there is kept.
expect 5 "undefined model" -- "$CFCERT" simulate --model idm --set z0=5 --csv "$work/u.csv"
has "$work/out" "undefined"
has "$work/u.csv" "undefined"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
