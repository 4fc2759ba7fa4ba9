#!/usr/bin/env bash
# End-to-end checks of the cfcert command line: outputs, errors, exit codes.
source "$(dirname "$0")/harness.sh"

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

# The IDM settling 50 m behind a stopped car: interval boxes grow past any
# use round its spiral (an uncertain stop), QR boxes reach the end.
expect 5 "interval arithmetic, wrapped" -- "$CFCERT" simulate --model idm --set z0=50 --set T=60 --arithmetic interval --json "$work/wrap.json"
has "$work/wrap.json" '"completed": false'
has "$work/wrap.json" '"certain": false'
has "$work/out" "try --arithmetic qr"
has "$work/out" "enclosures wider than 1e-6 from t="
expect 0 "qr arithmetic" -- "$CFCERT" simulate --model idm --set z0=50 --set T=60 --arithmetic qr --json "$work/qr.json" --csv "$work/qr.csv"
has "$work/qr.json" '"arithmetic": "qr"'
has "$work/qr.json" '"completed": true'
has "$work/qr.csv" "^t,v_lo,v_hi,z_lo,z_hi"
[ "$(wc -l <"$work/qr.csv")" -eq 60002 ] && ok || bad "qr csv rows: $(wc -l <"$work/qr.csv")"
python3 -c "import json,sys; s=json.load(open(sys.argv[1]))['summary']; sys.exit(0 if s['max_width_speed'] < 1e-9 and s['wide_time'] is None and 6.8 < s['min_spacing'] < 7 else 1)" "$work/qr.json" && ok || bad "qr run not narrow or not near the paper's stop"
python3 -c "import json,sys; s=json.load(open(sys.argv[1]))['summary']; sys.exit(0 if 10 < s['wide_time'] < 24 else 1)" "$work/wrap.json" && ok || bad "the wrapped interval run does not say when it grew wide"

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
expect 2 "a csv in a missing folder, refused before the run" -- "$CFCERT" simulate --model newell --set T=1 --csv "$work/no/such/dir/t.csv"
has "$work/err" "command line: --csv: .*no folder"
has "$work/err" "cannot write"

# Every output path is looked at before any work: no verdict is computed
# (no table printed) for a run whose outputs cannot be written.
expect 2 "certify --json into a missing folder, refused before the run" -- "$CFCERT" certify "$SPECS/idm.json" --json "$work/no/such/r.json"
has "$work/err" "command line: --json: "
if grep -q "verdict" "$work/out"; then bad "certify computed verdicts before refusing its --json"; else ok; fi
touch "$work/a-file"
expect 2 "certify --report onto a file, refused before the run" -- "$CFCERT" certify "$SPECS/idm.json" --report "$work/a-file"
if grep -q "verdict" "$work/out"; then bad "certify computed verdicts before refusing its --report"; else ok; fi

# The model becomes undefined: exit 5, and the trace up to there is kept.
expect 5 "undefined model" -- "$CFCERT" simulate --model idm --set z0=5 --csv "$work/u.csv"
has "$work/out" "undefined"
has "$work/u.csv" "undefined"

# certify: verdict table, JSON report, exit codes 0 / 1 / 3 / 2, replay.
expect 0 "certify Lemma 3.1" -- "$CFCERT" certify "$SPECS/newell-lemma-3-1.json" --json "$work/l31.json"
has "$work/out" "^comfort-jam-spacing  *certified"
has "$work/out" "^forward-travel  *certified"
has "$work/l31.json" '"verdict": "certified"'
has "$work/l31.json" '"exit_code": 0'
has "$work/l31.json" '"max": "1.6"'
expect 1 "certify BDA-Newell" -- "$CFCERT" certify "$SPECS/bda-newell.json" --principle comfort-jam-spacing --principle bounded-deceleration --json "$work/bda.json"
has "$work/out" "^comfort-jam-spacing  *violated .*z(t+e) >= zeta fails"
has "$work/out" "^bounded-deceleration  *certified"
has "$work/bda.json" '"counterexample"'
has "$work/bda.json" '"exact": "30"'
expect 0 "replay a report" -- "$CFCERT" replay "$work/bda.json"
has "$work/out" "^confirmed    comfort-jam-spacing/spacing"
# A counterexample on its own, and one tampered with (now z = 600: no violation).
python3 -c "import json,sys; r=json.load(open(sys.argv[1])); json.dump(r['principles'][0]['one_step']['counterexample'], open(sys.argv[2],'w'))" "$work/bda.json" "$work/cx.json"
expect 0 "replay one counterexample" -- "$CFCERT" replay "$work/cx.json"
sed 's/"z": {"decimal": "[^"]*", "exact": "[^"]*"}/"z": {"exact": "600"}/' "$work/cx.json" >"$work/cx-bad.json"
has "$work/cx-bad.json" '"exact": "600"'
expect 1 "replay a tampered counterexample" -- "$CFCERT" replay "$work/cx-bad.json"
has "$work/out" "^NOT confirmed"
# For all time: Krauss dawdling for one step at 15 breaks bounded deceleration;
# the report names the sequence and replay re-encloses the run to it.
printf '{"model": "krauss", "dt": 0.1, "leader": {"type": "stationary"}, "initial": {"type": "box", "v": 20, "z": 200}, "principles": {"bounded-deceleration": {}}}' >"$work/krauss-dawdle.json"
expect 1 "a dawdling sequence violates for all time" -- "$CFCERT" certify "$work/krauss-dawdle.json" --json "$work/kd.json"
has "$work/out" "^bounded-deceleration  *violated  *trace .*step 15"
expect 0 "replay the for-all-time violation" -- "$CFCERT" replay "$work/kd.json"
has "$work/out" "^confirmed    bounded-deceleration/deceleration (/principles/0/all_time/violation/replay): for all time, from v = 20 m/s, z = 200 m, at step 15 (t = 1.5 s), dawdle 0, 1 from step 15, 0 from step 16"
python3 -c "import json,sys; r=json.load(open(sys.argv[1])); t=r['principles'][0]['all_time']['violation']['replay']; t['dawdle_changes']=[]; json.dump(t, open(sys.argv[2],'w'))" "$work/kd.json" "$work/kd-none.json"
expect 1 "the same run without its dawdling step does not replay" -- "$CFCERT" replay "$work/kd-none.json"
has "$work/out" "^NOT confirmed .*does not certainly fail at step 15"
sed 's/"dawdle": "0"/"dawdle": "2"/' "$work/kd-none.json" >"$work/kd-bad.json"
expect 2 "a dawdling outside [0, 1]" -- "$CFCERT" replay "$work/kd-bad.json"
has "$work/err" "kd-bad.json: /dawdle: expected a dawdling in \[0, 1\], got 2"
expect 3 "certify with a spent budget" -- "$CFCERT" certify "$SPECS/gipps.json" --principle comfort-jam-spacing --max-boxes 2
has "$work/out" "inconclusive .*unresolved; smallest"
expect 0 "json report to stdout" -- "$CFCERT" certify --model newell --principle speed-limit --json -
has "$work/out" '"one_step"'
has "$work/err" "^speed-limit  *certified"
expect 0 "principles" -- "$CFCERT" principles
for p in comfort-jam-spacing minimum-jam-spacing forward-travel speed-limit minimum-time-gap bounded-acceleration \
         bounded-deceleration safe-stopping-distance bounded-jerk maximum-speed well-defined; do has "$work/out" "^$p "; done
printf '{"model": "newell", "principles": ["comfort-jam-spacing", "fast-travel"]}' >"$work/badp.json"
expect 2 "unknown principle" -- "$CFCERT" certify "$work/badp.json" --json "$work/never.json"
has "$work/err" 'badp.json: /principles/1: expected a principle name'
[ -e "$work/never.json" ] && bad "report written on bad input" || ok
printf '{"model": "newell", "domain": {"z": {"min": 10, "max": 5}}}' >"$work/badd.json"
expect 2 "inverted domain" -- "$CFCERT" certify "$work/badd.json"
has "$work/err" 'badd.json: /domain/z: expected min <= max, got 10 > 5'
printf '{"model": "newell", "principles": {"speed-limit": {"premises": ["bounded-jerk"]}}}' >"$work/badq.json"
expect 2 "premise without a state form" -- "$CFCERT" certify "$work/badq.json"
has "$work/err" '/principles/speed-limit/premises/0: expected a principle with a premise form'
expect 2 "bounded leader in simulate" -- "$CFCERT" simulate "$SPECS/newell-lemma-3-1.json"
has "$work/err" "newell-lemma-3-1.json: /dt: expected a single time step"

# Reports and specs match their schemas (Debian's python3-jsonschema).
validate() { /usr/bin/python3 "$(dirname "$0")/validate_json.py" "$@"; }
specs=()
for f in "$SPECS"/*.json; do case "$f" in *schema.json) ;; *) specs+=("$f") ;; esac; done
expect 0 "bundled specs match specs/spec.schema.json" -- validate "$SPECS/spec.schema.json" "${specs[@]}"
printf '{"model": "newell", "colour": 1}' >"$work/colour.json"
expect 1 "the spec schema rejects an unknown key" -- validate "$SPECS/spec.schema.json" "$work/colour.json"
has "$work/out" "colour"
# Every bundled spec: certify, validate the report, replay its counterexamples.
for f in "${specs[@]}"; do
  name=$(basename "$f" .json)
  "$CFCERT" certify "$f" --time-limit 1 --json "$work/$name.report.json" --certificate "$work/$name.cert.json" >"$work/$name.out" 2>&1
  rc=$?
  case $rc in 0|1|3) ok ;; *) bad "certify $name: exit $rc" ;; esac
  # A person reads the table: counts agree with their nouns, no fraction of
  # more than 12 characters, no float noise like 124.99900000000001.
  if grep -En "(^|[^0-9])1 (boxes|cells|steps|traces|specs)|[0-9]{6,}/[0-9]{6,}|[0-9]\.[0-9]*0000000000[0-9]" "$work/$name.out"; then
    bad "$name: the table has unreadable numbers or wrong plurals (above)"
  else ok; fi
  expect 0 "$name report matches the schema" -- validate "$SPECS/certify-report.schema.json" "$work/$name.report.json"
  # Its certificate: valid, matching the spec, and proving every certified verdict of the report.
  expect 0 "$name certificate matches the schema" -- validate "$SPECS/certificate.schema.json" "$work/$name.cert.json"
  # (Nothing certified within the second: a certificate of nothing, rejected as such.)
  if grep -q '"principle"' "$work/$name.cert.json"; then
    expect 0 "$name certificate checks" -- "$CFCERT" check "$work/$name.cert.json" --spec "$f" --partial
  else
    expect 6 "$name certificate of nothing" -- "$CFCERT" check "$work/$name.cert.json" --spec "$f" --partial
    has "$work/out" "the certificate proves nothing"
  fi
  expect 0 "$name certificate proves every certified verdict" -- /usr/bin/python3 -c '
import json, sys
report, cert = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
claims = {c["principle"]: c for c in cert["principles"]}
for p in report["principles"]:
    for kind in ("one_step", "all_time"):
        if p.get(kind, {}).get("verdict") == "certified" and kind not in claims.get(p["id"], {}):
            sys.exit(p["id"] + ": " + kind + " certified but not in the certificate")
' "$work/$name.report.json" "$work/$name.cert.json"
  expect 0 "$name counterexamples read as their formulas failing" -- /usr/bin/python3 "$ROOT_DIR/tests/check_sides.py" "$work/$name.report.json"
  if grep -q '"counterexample"\|"violation"' "$work/$name.report.json"; then
    expect 0 "$name counterexamples replay" -- "$CFCERT" replay "$work/$name.report.json"
    has "$work/out" "^replayed .*: [0-9]* confirmed$"
  else
    expect 0 "$name: a report without counterexamples has nothing to replay" -- "$CFCERT" replay "$work/$name.report.json"
    has "$work/out" "^nothing to replay: "
  fi
done

# Progress: one line redrawn on a terminal's standard error, cleared when
# done; nothing at all when standard error is a file. Krauss behind any
# leader at e = 0.5 s is a question the time limits below cut short.
printf '{"model": "krauss", "dt": 0.5, "leader": {"type": "bounded", "max_speed": 30, "max_decel": 3}}' >"$work/slow.json"
expect 3 "progress on a terminal" -- /usr/bin/python3 "$ROOT_DIR/tests/progress_pty.py" "$CFCERT" certify "$work/slow.json" --principle minimum-jam-spacing --time-limit 1.5
has "$work/out" 'slow.json: minimum-jam-spacing, one step, [0-9,]* boxes ([0-9,]*/s), [0-9.]* s'
has "$work/out" '\\r\\x1b\[Kprinciple  *verdict'
expect 3 "no progress line with --no-progress" -- /usr/bin/python3 "$ROOT_DIR/tests/progress_pty.py" "$CFCERT" certify "$work/slow.json" --principle minimum-jam-spacing --time-limit 1 --no-progress
if grep -q 'boxes (' "$work/out"; then bad "--no-progress still shows progress"; else ok; fi
expect 3 "no progress when standard error is a file" -- "$CFCERT" certify "$work/slow.json" --principle minimum-jam-spacing --time-limit 1
if grep -q $'\x1b' "$work/err" "$work/out" || grep -q 'boxes (' "$work/err"; then bad "progress escapes in a file"; else ok; fi
expect 1 "progress for all time" -- /usr/bin/python3 "$ROOT_DIR/tests/progress_pty.py" "$CFCERT" certify "$SPECS/bda-newell-all-time.json" --principle minimum-jam-spacing --set beta=9.375 --time-limit 3
if grep -q 'minimum-jam-spacing, for all time, [0-9,]* \(boxes\|steps\|cells\)' "$work/out"; then ok; else bad "no progress for all time"; head -c 900 "$work/out"; fi

# Times in a CSV are k e rounded once: 0.001 s steps read 124.999, not 124.99900000000001.
expect 0 "simulate: CSV times" -- "$CFCERT" simulate "$SPECS/idm.json" --csv "$work/idm.csv"
if grep -Eq "^[0-9]+\.[0-9]{5,}," "$work/idm.csv"; then bad "CSV times carry float noise: $(grep -Em1 "^[0-9]+\.[0-9]{5,}," "$work/idm.csv")"; else ok; fi
has "$work/idm.csv" "^124.999,"
# Differences of times are one rounding too (time_to_stop 48.486, not 48.486000000000004).
expect 0 "simulate: figures of times" -- "$CFCERT" simulate "$SPECS/idm.json" --json "$work/idm-times.json"
has "$work/idm-times.json" '"time_to_stop": 48.486,'

expect 0 "simulate --json" -- "$CFCERT" simulate "$SPECS/idm.json" --json "$work/idm-sim.json"
expect 0 "the simulation report matches its schema" -- validate "$SPECS/simulation.schema.json" "$work/idm-sim.json"
expect 5 "simulate where the model is undefined" -- "$CFCERT" simulate "$SPECS/idm.json" --set z0=4 --json "$work/idm-undef.json"
expect 0 "an undefined run's report matches the schema" -- validate "$SPECS/simulation.schema.json" "$work/idm-undef.json"
has "$work/idm-sim.json" '"format": "cfcert-simulation-report"'
# Every JSON output names its format and version.
expect 0 "diagram --json" -- "$CFCERT" diagram "$SPECS/newell.json" --json "$work/diag.json"
has "$work/diag.json" '"format": "cfcert-diagram-report"'
expect 0 "equilibria --json" -- "$CFCERT" equilibria "$SPECS/idm.json" --json "$work/eq.json"
has "$work/eq.json" '"format": "cfcert-equilibria-report"'
for f in "$work/diag.json" "$work/eq.json" "$work/idm-sim.json"; do has "$f" '"version": 1'; done
# Decimals for a person: 0.0001, not 1e-04.
if grep -h '"decimal": "[-0-9.]*e-0[1-4]"' "$work"/*.report.json; then bad "a report's decimal is in exponent form (above)"; else ok; fi

# For all time: an invariant, and a violating trace with its CSV.
# The metrics of a violating trace come from a narrow enclosure: BDA-Newell
# at beta = 9.375 stops just short of zeta with v(t+e) ~ -0.0009 m/s, which
# a blown-up box once reported as -44.8 m/s and 298 m.
expect 1 "all time: BDA-Newell at beta = 9.375" -- "$CFCERT" certify "$SPECS/bda-newell-all-time.json" --principle forward-travel --set beta=9.375 --json "$work/bda-9375.json"
expect 0 "its metrics are those of a narrow enclosure" -- /usr/bin/python3 -c '
import json, sys
a = json.load(open(sys.argv[1]))["principles"][0]["all_time"]
m = a["metrics"]
assert m["max_width_speed"] <= 1e-3 and m["max_width_spacing"] <= 1e-3, m
assert -0.01 < m["min_speed"] < 0, m["min_speed"]
assert abs(m["final_spacing"] - 7) < 0.01, m["final_spacing"]
' "$work/bda-9375.json"
expect 0 "all time: BA-Newell" -- "$CFCERT" certify "$SPECS/ba-newell-all-time.json"
has "$work/out" "^comfort-jam-spacing  *certified  *inductive invariant .*z(t) >= zeta"
mkdir -p "$work/traces"
expect 1 "all time: BDA-Newell" -- "$CFCERT" certify "$SPECS/bda-newell-all-time.json" --principle comfort-jam-spacing --traces "$work/traces" --json "$work/bda-at.json"
has "$work/out" "^comfort-jam-spacing  *violated  *trace .*from v = 30 m/s, z = 55 m"
has "$work/traces/bda-newell-all-time-comfort-jam-spacing.csv" "^t,v_lo,v_hi,z_lo,z_hi"
has "$work/bda-at.json" '"all_time"'
has "$work/bda-at.json" '"min_spacing": -181.'  # the collision, 10 s past the violation
expect 0 "all-time report matches the schema" -- validate "$SPECS/certify-report.schema.json" "$work/bda-at.json"
printf '{"model": "newell", "initial": {"type": "box", "v": 0, "z": 5000}}' >"$work/farinit.json"
expect 2 "initial set outside the domain" -- "$CFCERT" certify "$work/farinit.json" --principle speed-limit
has "$work/err" "farinit.json: /initial/z: expected spacings inside the domain's z \[0, "
printf '{"model": "newell", "initial": {"type": "line"}}' >"$work/badinit.json"
expect 2 "unknown initial type" -- "$CFCERT" certify "$work/badinit.json"
has "$work/err" '/initial/type: expected one of "box", "equilibrium", "premises"'

# For all time by a grid invariant: the verdict, the report, the certificate and its tampering.
expect 1 "all time: a grid near the IDM's stop" -- "$CFCERT" certify "$SPECS/idm-stop-grid.json" --json "$work/grid.json" --certificate "$work/grid.cert.json"
has "$work/out" "^minimum-jam-spacing  *certified  *grid invariant .*cells of v in \[-2, 2\] m/s, z in \[5, 11\] m invariant"
has "$work/grid.json" '"invariant_cells"'
expect 6 "a grid certificate of part of a spec, whole by default" -- "$CFCERT" check "$work/grid.cert.json" --spec "$SPECS/idm-stop-grid.json"
has "$work/out" "asks for more than the certificate proves: comfort-jam-spacing is not proved for all time"
expect 0 "grid certificate checks" -- "$CFCERT" check "$work/grid.cert.json" --spec "$SPECS/idm-stop-grid.json" --partial
has "$work/out" "^what is proved:"
has "$work/out" "for all time from the box initial set v in \[-1, 1\] m/s, z in \[6, 9\] m, by a grid invariant"
/usr/bin/python3 - "$work/grid.cert.json" "$work/grid-k1.cert.json" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))
g = c["principles"][0]["all_time"]["grid"]
g["tree"] = " ".join(t if t in ("s", "o") else "1" for t in g["tree"].split())
json.dump(c, open(sys.argv[2], "w"))
PY
expect 6 "a grid certificate with every step count cut to 1" -- "$CFCERT" check "$work/grid-k1.cert.json"
has "$work/out" "rejected: minimum-jam-spacing, for all time (grid invariant), the cell .* which is not in W"
printf '{"model": "idm", "grid": {"cells": 0}}' >"$work/badgrid.json"
expect 2 "a grid of no cells" -- "$CFCERT" certify "$work/badgrid.json"
has "$work/err" "badgrid.json: /grid/cells: expected an integer in \[1, 1024\], got number 0"
printf '{"model": "idm", "grid": {"v": {"min": 1, "max": 1}}}' >"$work/badgrid.json"
expect 2 "a grid region of no width" -- "$CFCERT" certify "$work/badgrid.json"
has "$work/err" "badgrid.json: /grid/v: expected {\"min\", \"max\"} with min < max"

# Certificates: tampering, drift from the spec, bad files.
expect 0 "certificate of Lemma 3.1" -- "$CFCERT" certify "$SPECS/newell-lemma-3-1.json" --certificate "$work/l31.cert.json"
expect 0 "check Lemma 3.1" -- "$CFCERT" check "$work/l31.cert.json" --spec "$SPECS/newell-lemma-3-1.json" --require-all
has "$work/out" "^valid: 5 principles"
has "$work/out" "claims on model newell, leader bounded, e in \[0, 1.6\] s"
sed 's/"max": "1.6"/"max": "1.7"/' "$work/l31.cert.json" >"$work/l31-e.cert.json"
expect 6 "a step range nudged past tau is rejected" -- "$CFCERT" check "$work/l31-e.cert.json"
has "$work/out" "^rejected: comfort-jam-spacing, one step, obligation spacing: entry 0"
sed 's/"alpha": "0.73"/"alpha": "0.8"/' "$work/l31.cert.json" >"$work/l31-a.cert.json"
expect 0 "a parameter the proof does not read: valid on its own" -- "$CFCERT" check "$work/l31-a.cert.json"
expect 6 "... but not the spec's" -- "$CFCERT" check "$work/l31-a.cert.json" --spec "$SPECS/newell-lemma-3-1.json"
has "$work/out" "/principles/0/problem/parameters/alpha: the certificate has 0.8, the spec 0.73"
expect 6 "a spec principle left unproved" -- "$CFCERT" check "$work/l31.cert.json" --spec "$SPECS/newell.json" --require-all
# A box removed from the longest cover of simplified Gipps (made in the loop above).
/usr/bin/python3 -c '
import json, sys
c = json.load(open(sys.argv[1]))
o = max((o for p in c["principles"] for o in p.get("one_step", {}).get("obligations", [])), key=lambda o: len(o["cover"]))
o["cover"] = o["cover"].rsplit(" ", 1)[0]
json.dump(c, open(sys.argv[2], "w"))
' "$work/gipps-simplified.cert.json" "$work/gs-cut.cert.json"
expect 6 "a cover with a box removed" -- "$CFCERT" check "$work/gs-cut.cert.json"
has "$work/out" "^rejected: minimum-jam-spacing, one step, obligation spacing: the cover ends before the domain is covered (1 boxes missing"
printf '{"format": "cfcert-certificate", "version": 1, "tool": "x", "principles": [{"principle": "speed-limit", "problem": {}}]}' >"$work/badcert.json"
expect 2 "a malformed certificate" -- "$CFCERT" check "$work/badcert.json"
has "$work/err" "badcert.json: /principles/0/problem/model: expected a model name"
expect 2 "check without a file" -- "$CFCERT" check

# Second order: the IDM's minimum time gap, whose proof has tangent leaves
# t{...}; the premise they name counts bounds too (forward travel first).
printf '{"model": "idm", "parameters": {"mu": "100/3"}, "dt": 0.001, "leader": {"type": "stationary"}, "principles": {"minimum-time-gap": {"premises": ["forward-travel", "minimum-time-gap"]}}}' >"$work/idm-mtg.json"
expect 0 "the IDM's minimum time gap, certified by second order" -- "$CFCERT" certify "$work/idm-mtg.json" --no-progress --certificate "$work/idm-mtg.cert.json"
has "$work/out" "^minimum-time-gap  *certified"
grep -q 't{p=1;l=0.998832;m=[0-9/]*;v=0;z=7}' "$work/idm-mtg.cert.json" && ok || bad "no tangent leaf at the stop naming premise 1"
expect 0 "its certificate checks" -- "$CFCERT" check "$work/idm-mtg.cert.json" --spec "$work/idm-mtg.json"
sed 's/t{p=1;l=0.998832;/t{p=1;p=1;l=0.998832;/' "$work/idm-mtg.cert.json" >"$work/idm-mtg-twice.cert.json"
expect 2 "a tangent leaf naming p twice" -- "$CFCERT" check "$work/idm-mtg-twice.cert.json"
has "$work/err" "p given twice"
sed 's/t{p=1;l=0.998832;/t{p=1;l=0.9;/' "$work/idm-mtg.cert.json" >"$work/idm-mtg-lambda.cert.json"
expect 6 "a tangent leaf with another multiplier" -- "$CFCERT" check "$work/idm-mtg-lambda.cert.json"
has "$work/out" "second order does not show g >= 0 on the box"
# The closing invariant: Newell never speeds up behind a stopped car.
expect 1 "Newell for all time from its equilibrium line" -- "$CFCERT" certify "$SPECS/newell-all-time.json" --no-progress --certificate "$work/newell-at.cert.json"
has "$work/out" "^bounded-acceleration  *certified  *inductive invariant .*clearance <= tau v"
expect 0 "its certificate checks" -- "$CFCERT" check "$work/newell-at.cert.json"
/usr/bin/python3 -c '
import json, sys
c = json.load(open(sys.argv[1]))
for p in c["principles"]:
    for t in p.get("all_time", {}).get("invariant", {}).get("templates", []):
        t["b"] = "1"
json.dump(c, open(sys.argv[2], "w"))
' "$work/newell-at.cert.json" "$work/newell-at-b.cert.json"
expect 2 "a closing template with a deceleration" -- "$CFCERT" check "$work/newell-at-b.cert.json"
has "$work/err" "templates/0/b: expected only kind (a b belongs to a braking envelope)"
expect 2 "--require-all needs --spec" -- "$CFCERT" check "$work/l31.cert.json" --require-all

# Gates for CI: several specs, the worst exit code, JUnit XML.
expect 1 "several specs: the worst exit code" -- "$CFCERT" certify "$SPECS/newell-lemma-3-1.json" "$SPECS/bda-newell.json" --principle comfort-jam-spacing --junit "$work/j.xml"
has "$work/out" "^summary of 2 specs:"
has "$work/out" "^  certified       .*newell-lemma-3-1.json"
has "$work/out" "^  violated        .*bda-newell.json"
has "$work/out" "^exit 1$"
expect 0 "the JUnit XML parses" -- /usr/bin/python3 -c '
import sys, xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
assert root.tag == "testsuites" and root.get("tests") == "2" and root.get("failures") == "1", root.attrib
suites = root.findall("testsuite")
assert [len(s.findall("testcase")) for s in suites] == [1, 1]
failure = suites[1].find("testcase/failure")
assert failure.get("type") == "violated" and "z(t+e) >= zeta fails" in failure.get("message")
assert "\"obligation\": \"spacing\"" in failure.text
' "$work/j.xml"
expect 0 "JUnit: classnames without path dots, a timestamp, the host and the spec's hash" -- /usr/bin/python3 -c '
import sys, re, hashlib, xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
for suite, spec in zip(root.findall("testsuite"), sys.argv[2:]):
    assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d", suite.get("timestamp") or ""), suite.attrib
    assert suite.get("hostname"), suite.attrib
    props = {p.get("name"): p.get("value") for p in suite.findall("properties/property")}
    assert props["spec"] == spec, props
    assert props["spec_sha256"] == hashlib.sha256(open(spec, "rb").read()).hexdigest(), props
    for case in suite.findall("testcase"):
        name = case.get("classname")
        assert name.startswith("cfcert.") and "." not in name[len("cfcert."):], name
' "$work/j.xml" "$SPECS/newell-lemma-3-1.json" "$SPECS/bda-newell.json"
# A spec whose file name is not UTF-8: the JUnit XML stays well-formed.
odd="$work/odd"$'\xff'".json"
cp "$SPECS/newell-lemma-3-1.json" "$odd"
expect 0 "a spec file name that is not UTF-8" -- "$CFCERT" certify "$odd" --principle speed-limit --junit "$work/odd.xml"
expect 0 "its JUnit XML parses" -- /usr/bin/python3 -c '
import sys, xml.etree.ElementTree as ET
suite = ET.parse(sys.argv[1]).getroot().find("testsuite")
assert "\ufffd" in suite.get("name"), suite.get("name")
' "$work/odd.xml"
printf '{"model": "newell", "dt": -1}' >"$work/baddt.json"
expect 2 "a bad spec among several: exit 2, the others still run" -- "$CFCERT" certify "$SPECS/newell-lemma-3-1.json" "$work/baddt.json" --principle speed-limit --junit "$work/j2.xml"
has "$work/out" "^  certified       .*newell-lemma-3-1.json"
has "$work/out" "^  bad input       .*baddt.json"
has "$work/j2.xml" '<error type="bad input"'
expect 2 "--json with several specs needs a directory" -- "$CFCERT" certify "$SPECS/newell.json" "$SPECS/krauss.json" --json "$work/x.json"
has "$work/err" "--json: expected an existing directory when several specs are given"
mkdir -p "$work/reports"
expect 0 "--json DIR with several specs" -- "$CFCERT" certify "$SPECS/newell.json" "$SPECS/krauss.json" --principle comfort-jam-spacing --json "$work/reports" --certificate "$work/reports"
has "$work/reports/newell.report.json" '"verdict"'
has "$work/reports/krauss.certificate.json" '"cfcert-certificate"'

# The verdict matrix: docs/verdicts.md is what the tool computes now.
(cd "$SPECS/.." && "$CFCERT" matrix specs/*.json --out "$work/verdicts.md" 2>"$work/matrix.err")
case $? in 1) ok ;; *) bad "matrix of the bundled specs: exit $?, expected 1 (some violated)" ;; esac
has "$work/matrix.err" "skipping specs/spec.schema.json (a JSON Schema, not a spec)"
if diff -u "$SPECS/../docs/verdicts.md" "$work/verdicts.md" >"$work/verdicts.diff"; then ok; else
  bad "docs/verdicts.md is not current; regenerate it with: cfcert matrix specs/*.json --out docs/verdicts.md"
  cat "$work/verdicts.diff"
fi
has "$work/verdicts.md" "^| bda-newell-all-time | bda-newell | ✗ / ✗ | ✗ / ✗ | ✓ / ✗ |"
has "$work/verdicts.md" "^| newell-lemma-3-1 | newell | ✓ | · | ✓ |"

# The fundamental diagram and the stop.
expect 0 "diagram" -- "$CFCERT" diagram "$SPECS/gipps-simplified.json" --json "$work/fd.json"
has "$work/out" "certified"
has "$work/out" "triangular: V = min(v_f, (z - zeta)/T), T = ~1 s"
has "$work/fd.json" '"wave_speed": -\(6\.99\|7\.0\)'
expect 2 "diagram with a bad z-max" -- "$CFCERT" diagram --model newell --z-max 3
has "$work/err" "--z-max: expected a spacing in (zeta, 100000] m, got 3"
expect 0 "equilibria" -- "$CFCERT" equilibria "$SPECS/idm.json"
has "$work/out" "stable spiral; the approach spirals through v < 0"
expect 3 "equilibria without an isolated stop" -- "$CFCERT" equilibria --model krauss
has "$work/out" "no isolated stop"

"$CFCERT" certify "$SPECS/idm-all-time.json" --principle minimum-jam-spacing --certificate "$work/lead.cert.json" >/dev/null 2>&1
for steps in 9223372036854775808 2000001; do
  sed "s/\"steps\": [0-9]*/\"steps\": $steps/" "$work/lead.cert.json" >"$work/lead-$steps.cert.json"
  expect 6 "a lead-in of $steps steps is refused at once" -- timeout 20 "$CFCERT" check "$work/lead-$steps.cert.json"
done
has "$work/out" "more than the 2000000 a trace may have"
python3 -c "
import json, re, sys
c = json.load(open(sys.argv[1]))
g = c['principles'][0]['all_time']['grid']; g['tree'] = re.sub(r'\b[0-9]+\b', '1000000', g['tree'], count=1)
json.dump(c, open(sys.argv[2], 'w'))
" "$work/lead.cert.json" "$work/cell.cert.json"
expect 6 "a cell of 10^6 steps is refused at once" -- timeout 20 "$CFCERT" check "$work/cell.cert.json"
has "$work/out" "a step count of at most 4096"
# The time limit bounds every phase: three principles, one second each.
start=$(date +%s)
"$CFCERT" certify "$SPECS/idm-stop-grid.json" --set dt=0.0001 --time-limit 1 >/dev/null 2>&1
took=$(( $(date +%s) - start ))
[ "$took" -le 8 ] && ok || bad "--time-limit 1 with three principles took $took s"

# Custom models (docs/custom-models.md): the built-ins' formulas are the
# bundled model files; a bad formula is exit 2 with the file, the pointer
# and the column under a caret; certificates carry the definition.
for m in newell ba-newell bda-newell idm idm-2013 gipps-simplified gipps krauss; do
  "$CFCERT" models --formula "$m" >"$work/formula-$m.json"
  cmp -s "$work/formula-$m.json" "$SPECS/models/$m.json" && ok || bad "cfcert models --formula $m is not specs/models/$m.json"
done
expect 2 "models --formula of no model" -- "$CFCERT" models --formula nowell
has "$work/err" "--formula: expected a built-in model name"
bad_formula() {  # name, model object, expected message pattern
  printf '{"model": %s, "dt": 0.1}\n' "$2" >"$work/bad-$1.json"
  expect 2 "bad formula: $1" -- "$CFCERT" certify "$work/bad-$1.json"
  has "$work/err" "$3"
}
# A model defined nowhere in the domain: its one-step "certified" is
# vacuous, and says so.
printf '{"model": {"name": "nowhere", "update": "v", "defined_when": "z < -1000"}, "dt": 0.1, "principles": {"speed-limit": {}, "well-defined": {}}}\n' >"$work/nowhere.json"
expect 1 "a model defined nowhere" -- "$CFCERT" certify "$work/nowhere.json"
has "$work/out" "vacuous: the model is defined nowhere in the domain"
bad_formula syntax '{"name": "m", "update": "v + * z"}' "bad-syntax.json: /model/update, column 5: expected a number, a name or '('"
has "$work/err" '^      \^$'
bad_formula unknown '{"name": "m", "update": "v + e * alpah"}' "/model/update, column 9: expected a known name; did you mean alpha?"
bad_formula arity '{"name": "m", "update": "tanh(v, z)"}' "/model/update, column 1: expected tanh with 1 argument"
bad_formula power '{"name": "m", "update": "v ^ 1.5"}' "/model/update, column 5: expected an integer exponent"
bad_formula recursion '{"name": "m", "let": {"a": "b", "b": "a + v"}, "update": "a"}' "/model/let/a: expected definitions that do not use themselves, got the cycle a -> b -> a"
bad_formula let '{"name": "m", "let": {"a": "sqrt(v"}, "update": "a"}' "/model/let/a, column 7: expected"
bad_formula phase '{"name": "m", "update": "v", "phases": {"x": "v + 1"}}' "/model/phases/x, column 3: expected a condition"
bad_formula param '{"name": "m", "parameters": {"k": {"default": 2, "range": {"max": 1}}}, "update": "k"}' "/model/parameters/k/default: expected a default inside the parameter's range"
bad_formula inputs '{"name": "m", "update": "v", "inputs": {"a": {"min": 0, "max": 1}, "b": {"min": 0, "max": 1}}}' "/model/inputs: expected at most one bounded input"
bad_formula builtin '{"name": "idm", "update": "v"}' "/model/name: expected a name other than a built-in model's"
bad_formula setting '{"name": "m", "parameters": {"v0": {"default": 1}}, "update": "v0"}' "/model/parameters/v0: expected a parameter name that is not a setting's"
mkdir -p "$work/models"
printf '{"name": "m", "update": "v +"}\n' >"$work/models/broken.json"
printf '{"model": "models/broken.json"}\n' >"$work/uses-broken.json"
expect 2 "a broken model file is named" -- "$CFCERT" simulate "$work/uses-broken.json"
has "$work/err" "models/broken.json: /update, column 4: expected"
printf '{"model": "models/none.json"}\n' >"$work/missing-model.json"
expect 2 "a missing model file" -- "$CFCERT" simulate "$work/missing-model.json"
has "$work/err" "/model: expected a model name or the path of a model file"
expect 2 "an own parameter out of its range" -- "$CFCERT" simulate "$SPECS/acc-ctg.json" --set k1=11
has "$work/err" "command line: --set k1: expected a number in \[0, 10\] 1/s^2, got 11"
expect 0 "an own parameter by --set" -- "$CFCERT" simulate "$SPECS/acc-ctg.json" --set k1=0.5 --json "$work/acc.json"
has "$work/acc.json" '"k1": "0.5"'
expect 0 "a custom model's phases in the CSV" -- "$CFCERT" simulate "$SPECS/projected-braking.json" --csv "$work/pb.csv"
has "$work/pb.csv" "projected-braking"
has "$work/pb.csv" "bounded-acceleration"
printf '{"model": "%s", "dt": 0.1, "leader": {"type": "braking", "speed": 25, "decel": 3}, "principles": ["forward-travel", "well-defined"]}\n' \
  "$SPECS/models/acc-ctg.json" >"$work/acc-ft.json"
expect 0 "certify a custom model" -- "$CFCERT" certify --no-progress "$work/acc-ft.json" --certificate "$work/acc.cert.json"
expect 0 "its certificate checks against the spec" -- "$CFCERT" check --spec "$work/acc-ft.json" "$work/acc.cert.json"
expect 0 "the certificate matches the schema" -- validate "$SPECS/certificate.schema.json" "$work/acc.cert.json"
python3 -c "
import json, sys
c = json.load(open(sys.argv[1]))
c['principles'][0]['problem']['model_definition']['update'] += ' + 0'
json.dump(c, open(sys.argv[2], 'w'))
" "$work/acc.cert.json" "$work/acc-tampered.cert.json"
expect 2 "a definition that is not its hash's is refused" -- "$CFCERT" check "$work/acc-tampered.cert.json"
has "$work/err" "model_sha256: expected the SHA-256 of the model_definition"
sed 's/"default": 0.23/"default": 0.24/' "$SPECS/models/acc-ctg.json" >"$work/acc-other.json"
sed "s#$SPECS/models/acc-ctg.json#$work/acc-other.json#" "$work/acc-ft.json" >"$work/acc-ft-other.json"
expect 6 "a certificate of another formula is drift" -- "$CFCERT" check --spec "$work/acc-ft-other.json" "$work/acc.cert.json"
has "$work/out" "model_definition: the certificate's model"
# A built-in name over a custom definition would be checked as the built-in
# model, the definition ignored: refused, in certificates and reports alike.
python3 -c "
import json, sys
c = json.load(open(sys.argv[1]))
c['principles'][0]['problem']['model'] = 'bda-newell'
json.dump(c, open(sys.argv[2], 'w'))
" "$work/acc.cert.json" "$work/acc-renamed.cert.json"
expect 2 "a built-in model's name beside a custom definition is refused by check" -- "$CFCERT" check "$work/acc-renamed.cert.json"
has "$work/err" "problem/model_definition: expected nothing beside the built-in model \"bda-newell\""
expect 1 "a custom model's counterexample" -- "$CFCERT" certify --no-progress "$SPECS/acc-ctg.json" --principle comfort-jam-spacing --json "$work/acc-cx.json"
expect 0 "replays" -- "$CFCERT" replay "$work/acc-cx.json"
python3 -c "
import json, sys
r = json.load(open(sys.argv[1]))
r['principles'][0]['one_step']['counterexample']['model'] = 'newell'
json.dump(r, open(sys.argv[2], 'w'))
" "$work/acc-cx.json" "$work/acc-cx-renamed.json"
expect 2 "and, renamed to a built-in model, is refused by replay" -- "$CFCERT" replay "$work/acc-cx-renamed.json"
has "$work/err" "counterexample/model_definition: expected nothing beside the built-in model \"newell\""

# Parameter ranges (docs/regions.md): one-step certify over a range, region maps.
# json_edit IN OUT STATEMENT: IN's JSON as d, changed by a Python statement, written to OUT.
json_edit() { python3 -c "import json, sys; d = json.load(open(sys.argv[1])); $3; json.dump(d, open(sys.argv[2], 'w'))" "$1" "$2"; }
cat >"$work/capped.json" <<'JSON'
{"model": {"name": "capped", "update": "min(v + e * alpha, 30)"},
 "parameters": {"mu": {"min": 20, "max": 40}}, "dt": 0.1, "leader": {"type": "stationary"},
 "domain": {"v": {"min": 0, "max": 20}, "z": {"min": 0, "max": 100}}, "principles": {"speed-limit": {}},
 "resolution": {"mu": 0.01}}
JSON
expect 1 "a range with a violating value is violated" -- "$CFCERT" certify --no-progress "$work/capped.json" --json "$work/capped.report.json"
has "$work/out" "mu = 20 m/s"
expect 0 "its counterexample replays at its parameter value" -- "$CFCERT" replay "$work/capped.report.json"
expect 1 "region paves the range" -- "$CFCERT" region --no-progress "$work/capped.json" --json "$work/capped.regions.json" --csv "$work/capped.regions.csv" --svg "$work/capped.regions.svg"
has "$work/out" "violated to certified in"
expect 0 "the region report matches its schema" -- validate "$SPECS/region-report.schema.json" "$work/capped.regions.json"
has "$work/capped.regions.csv" "speed-limit,certified,mu,"
has "$work/capped.regions.svg" 'data-verdict="violated"'
expect 1 "region writes an HTML report" -- "$CFCERT" region --no-progress "$work/capped.json" --report "$work/capped-report"
has "$work/capped-report/index.html" "from <span class=\"violated\">violated</span> to <span class=\"certified\">certified</span> somewhere in"
has "$work/capped-report/index.html" "mu = 20 m/s: v(t+e) &lt;= mu fails"
sed 's/"min": 20, "max": 40/"min": 20.1, "max": 40/' "$work/capped.json" >"$work/capped-above.json"
expect 0 "a range above the threshold is one certified region" -- "$CFCERT" region --no-progress "$work/capped-above.json"
cat >"$work/capped-plane.json" <<'JSON'
{"model": {"name": "capped", "update": "min(v + e * alpha, 30)"},
 "parameters": {"mu": {"min": 20, "max": 21}, "alpha": {"min": 0.1, "max": 10}}, "dt": 0.1, "leader": {"type": "stationary"},
 "domain": {"v": {"min": 0, "max": 20}, "z": {"min": 0, "max": 100}}, "principles": {"speed-limit": {}},
 "resolution": {"mu": 0.001, "alpha": 0.01}}
JSON
expect 1 "region progress on a terminal" -- /usr/bin/python3 "$ROOT_DIR/tests/progress_pty.py" "$CFCERT" region "$work/capped-plane.json" --time-limit 2 --max-regions 10000000
if grep -q 'speed-limit, [0-9,]* regions\? ([0-9,]*/s), certified/violated/unknown [0-9.~]*/' "$work/out"; then ok; else bad "no region progress"; head -c 900 "$work/out"; fi
expect 2 "region needs a range" -- "$CFCERT" region --no-progress "$SPECS/newell.json"
has "$work/err" "/parameters: expected a parameter given as a range"
expect 2 "simulate needs one value per parameter" -- "$CFCERT" simulate "$work/capped.json"
has "$work/err" "/parameters/mu: expected one value"
expect 2 "a resolution names a ranging parameter" -- "$CFCERT" region --no-progress "$work/capped.json" --resolution beta=0.1
expect 0 "Lemma 3.1 for every parameter, with a certificate" -- "$CFCERT" certify --no-progress "$SPECS/newell-lemma-3-1-parameters.json" --certificate "$work/l31.cert.json"
expect 0 "its certificate checks against the spec" -- "$CFCERT" check --spec "$SPECS/newell-lemma-3-1-parameters.json" "$work/l31.cert.json"
json_edit "$work/l31.cert.json" "$work/l31-wider.cert.json" "d['principles'][0]['problem']['domain']['tau']['min'] = '0.4'"
expect 6 "a certificate over another parameter range is drift" -- "$CFCERT" check --spec "$SPECS/newell-lemma-3-1-parameters.json" "$work/l31-wider.cert.json"

# For all time over a range (docs/regions.md): BDA-Newell's beta threshold.
sed 's/"min": 1, "max": 12/"min": 9, "max": 10/' "$SPECS/bda-newell-beta-region.json" >"$work/bda-beta.json"
expect 1 "for all time over a range, a collision at a value of it" -- "$CFCERT" certify --no-progress "$work/bda-beta.json" --json "$work/bda-beta.report.json"
has "$work/out" "violated      trace"
has "$work/out" "beta = 9, from v = 30 m/s"
expect 0 "its report matches the schema" -- validate "$SPECS/certify-report.schema.json" "$work/bda-beta.report.json"
expect 0 "its trace replays at that value" -- "$CFCERT" replay "$work/bda-beta.report.json"
has "$work/out" "for all time, beta = 9, from v = 30 m/s"
has "$work/out" "(/principles/0/one_step/counterexample): beta = 9, v = 30 m/s"
json_edit "$work/bda-beta.report.json" "$work/bda-beta-other.report.json" "d['principles'][0]['all_time']['violation']['parameter_point']['beta'] = '9.5'"
expect 1 "a trace claimed at another value of the range is not confirmed" -- "$CFCERT" replay "$work/bda-beta-other.report.json"
has "$work/out" "its beta is 9.5, its replay's 9"
expect 1 "region for all time brackets the threshold" -- "$CFCERT" region --no-progress "$work/bda-beta.json" --resolution beta=0.05 --json "$work/bda-beta.regions.json" --report "$work/bda-beta-report"
has "$work/out" "for all time, beta in \[9, 10\]"
has "$work/out" "violated to certified in \[9.375,"
expect 0 "the region report with traces matches its schema" -- validate "$SPECS/region-report.schema.json" "$work/bda-beta.regions.json"
has "$work/bda-beta.regions.json" '"parameter_point"'
has "$work/bda-beta-report/index.html" "for all time: beta = "
expect 1 "every beta in [9.385, 12], for all time, with a certificate (one step alone is violated)" -- "$CFCERT" certify --no-progress "$ROOT_DIR/proofs/bda-newell-beta-range/spec.json" --certificate "$work/bda-range.cert.json"
expect 0 "the checker proves it for every beta in the range" -- "$CFCERT" check --spec "$ROOT_DIR/proofs/bda-newell-beta-range/spec.json" "$work/bda-range.cert.json" --require-all
has "$work/out" "beta in \[9.385, 12\] m/s^2"
json_edit "$work/bda-range.cert.json" "$work/bda-range-wider.cert.json" "d['principles'][0]['problem']['domain']['beta']['min'] = '9'"
expect 6 "the same proof over a wider range is rejected" -- "$CFCERT" check "$work/bda-range-wider.cert.json"
expect 1 "the IDM near its stop over an (alpha, beta) band (comfort jam spacing and forward travel violated)" -- "$CFCERT" certify --no-progress "$SPECS/idm-stop-grid-range.json" --certificate "$work/stop-band.cert.json"
has "$work/out" "minimum-jam-spacing  *certified  *grid invariant"
expect 0 "its grid over the band is proved again by the checker" -- "$CFCERT" check "$work/stop-band.cert.json"
json_edit "$work/stop-band.cert.json" "$work/stop-band-wider.cert.json" "d['principles'][0]['problem']['domain']['alpha']['max'] = '1'"
expect 6 "and refused for a wider band" -- "$CFCERT" check "$work/stop-band-wider.cert.json"
json_edit "$work/stop-band.cert.json" "$work/stop-band-unlisted.cert.json" "d['principles'][0]['problem']['ranged'].remove('alpha')"
expect 2 "a parameter's range left in the domain but not listed as ranging is an input error" -- "$CFCERT" check "$work/stop-band-unlisted.cert.json"
has "$work/err" "/principles/0/problem/domain/alpha"

cat >"$work/diagram-one.json" <<'JSON'
{"model": "newell", "parameters": {"zeta": 7, "tau": 1.6, "mu": 30}, "dt": 0.1, "diagram": {"z_max": 100}}
JSON
sed 's/"tau": 1.6/"tau": {"min": 1.6, "max": 3}/; s/"dt": 0.1,/"dt": 0.1, "domain": {"v": {"min": 0, "max": 30}, "z": {"min": 0, "max": 100}},/' \
  "$work/diagram-one.json" >"$work/diagram-range.json"
expect 0 "a diagram certificate at one tau" -- "$CFCERT" diagram "$work/diagram-one.json" --certificate "$work/diagram-one.cert.json"
expect 2 "does not stand for a spec whose tau ranges" -- "$CFCERT" check --spec "$work/diagram-range.json" "$work/diagram-one.cert.json"
has "$work/err" "/parameters/tau: expected one value"

# SUMO interop (docs/sumo.md): import, export, certify --sumo, trajectory leaders, audit.
expect 0 "sumo-idm is listed with SUMO's defaults" -- "$CFCERT" models
has "$work/out" "^sumo-idm: SUMO 1.15's IDM"
has "$work/out" "^sumo-krauss: SUMO 1.15's Krauss"
expect 0 "its formula is printed" -- "$CFCERT" models --formula sumo-idm
has "$work/out" '"name": "sumo-idm"'
for m in idm krauss; do
  expect 0 "the bundled $m vType imports" -- "$CFCERT" sumo import "$SPECS/sumo/default.rou.xml" --vtype $m --lane-speed 30 --out "$work/imported-$m.json"
  if python3 - "$work/imported-$m.json" "$SPECS/sumo-$m.json" "sumo-$m" <<'PY'
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
sys.exit(0 if a["parameters"] == b["parameters"] and a["model"] == b["model"] == sys.argv[3] and a["dt"] == b["dt"] else 1)
PY
  then ok; else bad "specs/sumo-$m.json holds what cfcert sumo import writes for specs/sumo/default.rou.xml"; fi
done
has "$work/imported-krauss.json" '"sigma": "0.5"'
expect 0 "sumo-krauss: well-defined, forward travel and the speed limit certified one step ahead, dawdling included" -- \
  "$CFCERT" certify --no-progress "$SPECS/sumo-krauss.json" --principle well-defined --principle forward-travel --principle speed-limit --certificate "$work/krauss.cert.json"
expect 0 "and checked, SUMO's guarded divisions included" -- "$CFCERT" check "$work/krauss.cert.json"
# At 0.01 s Krauss undercuts minGap only within 0.01 v of it: a sliver along
# the box's face z = zeta, where floor() and if() give no derivatives; the
# points beside the premise's boundary (or the box's lowest corner) find it
# on the first boxes (the middle did not in 200000 boxes).
expect 1 "a violation on a sliver along a face is found beside it" -- "$CFCERT" certify --no-progress --sumo "$SPECS/sumo/default.rou.xml#krauss" --set dt=0.01 --principle comfort-jam-spacing
has "$work/out" "comfort-jam-spacing  *violated  *[0-9] .*z = ~*7\.50*[0-9]* m, e = 0.01 s"
cat >"$work/types.rou.xml" <<'XML'
<routes>
  <vType id="a" carFollowModel="IDM" sigma="0.5" color="red" speedDev="0"><param key="x" value="1"/></vType>
  <vType id="krauss" stepping="0.1" apparentDecel="3"/>
  <vType id="delta3" carFollowModel="IDM" delta="3"/>
  <vType id="fine" carFollowModel="IDM" stepping="0.1"/>
  <vType id="action" carFollowModel="IDM" actionStepLength="0.5"/>
  <vType id="word" carFollowModel="IDM" accel="fast"/>
  <vType id="random" carFollowModel="IDM" speedFactor="normc(1,0.1,0.8,1.2)"/>
  <vType id="w99" carFollowModel="W99"/>
</routes>
XML
expect 0 "an IDM vType imports, its unused attributes named" -- "$CFCERT" sumo import "$work/types.rou.xml" --vtype a
has "$work/err" "warning: .*#a: sigma not used: SUMO's IDM does not dawdle"
has "$work/err" "warning: .*#a: color not used"
has "$work/err" "warning: .*#a: <param> not used"
expect 2 "a vType the file does not have names those it has" -- "$CFCERT" sumo import "$work/types.rou.xml" --vtype b
has "$work/err" "/vType\[@id='b'\]: expected a vType of that id (the file has a, krauss, delta3"
expect 0 "SUMO's default model, Krauss, is sumo-krauss" -- "$CFCERT" sumo import "$work/types.rou.xml" --vtype krauss
has "$work/out" '"model": "sumo-krauss"'
has "$work/err" "warning: .*#krauss: stepping not used: SUMO's Krauss does not use it"
has "$work/err" "warning: .*#krauss: apparentDecel not used: .*sumo-krauss takes its leader's to be its own decel"
expect 2 "a model cfcert does not run" -- "$CFCERT" sumo import "$work/types.rou.xml" --vtype w99
has "$work/err" "@carFollowModel: expected IDM or Krauss"
expect 2 "delta other than 4" -- "$CFCERT" sumo import "$work/types.rou.xml" --vtype delta3
has "$work/err" "@delta: expected 4"
expect 2 "more than 4 IDM sub-steps per step" -- "$CFCERT" sumo import "$work/types.rou.xml" --vtype fine
has "$work/err" "@stepping: expected a stepping that gives SUMO's IDM at most 4 sub-steps"
expect 0 "fine at a step of 0.1 s" -- "$CFCERT" sumo import "$work/types.rou.xml" --vtype fine --step-length 0.1
expect 2 "an action step other than the step" -- "$CFCERT" sumo import "$work/types.rou.xml" --vtype action
expect 2 "an attribute that is not a number" -- "$CFCERT" sumo import "$work/types.rou.xml" --vtype word
has "$work/err" "/vType\[@id='word'\]/@accel: expected a decimal number, got \"fast\""
expect 0 "a random speed factor makes mu a range" -- "$CFCERT" sumo import "$work/types.rou.xml" --vtype random --lane-speed 30 --out "$work/random.json"
has "$work/random.json" '"min": "24"'
has "$work/random.json" '"max": "36"'
printf '<routes><vType id="x"' >"$work/broken.rou.xml"
expect 2 "malformed XML" -- "$CFCERT" sumo import "$work/broken.rou.xml" --vtype x
has "$work/err" "broken.rou.xml: byte"
expect 4 "a missing file" -- "$CFCERT" sumo import "$work/none.rou.xml" --vtype x
expect 2 "certify --sumo needs FILE#VTYPE" -- "$CFCERT" certify --sumo "$work/types.rou.xml"
expect 2 "certify takes a spec or --sumo, not both" -- "$CFCERT" certify "$SPECS/idm.json" --sumo "$work/types.rou.xml#a"
expect 1 "certify --sumo certifies the vType (forward travel certified, comfort jam spacing violated)" -- \
  "$CFCERT" certify --no-progress --sumo "$work/types.rou.xml#a" --principle forward-travel --principle comfort-jam-spacing
has "$work/out" "forward-travel  *certified"
has "$work/out" "comfort-jam-spacing  *violated"
expect 0 "a sumo-idm spec exports as a vType" -- "$CFCERT" sumo export "$SPECS/sumo-idm.json" --id car --out "$work/car.rou.xml"
has "$work/car.rou.xml" '<vType id="car" carFollowModel="IDM" accel="2.6" decel="4.5" emergencyDecel="9" tau="1" minGap="2.5" length="5" maxSpeed="55.55"'
expect 0 "a sumo-krauss spec exports as a Krauss vType with its sigma" -- "$CFCERT" sumo export "$SPECS/sumo-krauss.json" --id k
has "$work/out" '<vType id="k" carFollowModel="Krauss" accel="2.6" decel="4.5" emergencyDecel="9" tau="1" minGap="2.5" length="5" maxSpeed="55.55" sigma="0.5"'
expect 2 "a model that is not SUMO's does not export" -- "$CFCERT" sumo export "$SPECS/idm.json"
expect 2 "nor does a spec whose parameters range" -- "$CFCERT" sumo export "$work/random.json"
has "$work/err" "/parameters/mu: expected one value, or --lane-speed L"
expect 0 "a certified mu range on a lane exports as the speed factor's cut-offs" -- "$CFCERT" sumo export "$work/random.json" --id r --lane-speed 30 --out "$work/random.rou.xml"
has "$work/random.rou.xml" 'speedFactor="normc(1,0.1,0.8,1.2)" speedDev="0.1"'
expect 0 "which imports back to the same range" -- "$CFCERT" sumo import "$work/random.rou.xml" --vtype r --lane-speed 30
has "$work/out" '"min": "24"'
has "$work/out" '"max": "36"'
expect 0 "cut-offs of 4 decimals inside the range on another lane" -- "$CFCERT" sumo export "$work/random.json" --lane-speed 35
has "$work/out" 'speedFactor="normc(0.85715,0.1,0.6858,1.0285)"'
cat >"$work/factors.rou.xml" <<'XML'
<routes>
  <vType id="t" carFollowModel="Krauss" speedFactor="0.801875" speedDev="0"/>
  <vType id="d" carFollowModel="Krauss" speedFactor="normc(1,0,0.5,1.5)" speedDev="0.1"/>
  <vType id="n" carFollowModel="Krauss" speedFactor="norm(1,0.6)"/>
</routes>
XML
expect 0 "SUMO rounds a speed factor to 4 decimals, and so does import" -- "$CFCERT" sumo import "$work/factors.rou.xml" --vtype t --lane-speed 25
has "$work/out" '"mu": "20.0475"'
expect 0 "a given speedDev is the distribution's deviation" -- "$CFCERT" sumo import "$work/factors.rou.xml" --vtype d --lane-speed 30
has "$work/out" '"min": "15"'
expect 2 "norm() has no cut-offs" -- "$CFCERT" sumo import "$work/factors.rou.xml" --vtype n --lane-speed 30
has "$work/err" "SUMO's norm has no cut-offs"
printf '{"model": "sumo-krauss", "parameters": {"mu": {"min": "25.00023", "max": "25.00047"}}}' >"$work/narrow.json"
expect 2 "a range holding no 4-decimal factor on the lane" -- "$CFCERT" sumo export "$work/narrow.json" --lane-speed 30
printf '{"model": "sumo-krauss", "parameters": {"mu": "25"}}' >"$work/mu25.json"
expect 0 "one mu on a lane: its factor" -- "$CFCERT" sumo export "$work/mu25.json" --lane-speed 25
has "$work/out" 'speedFactor="1" speedDev="0"'
expect 2 "whose factor SUMO would round" -- "$CFCERT" sumo export "$work/mu25.json" --lane-speed 30
printf '{"model": "sumo-krauss", "parameters": {"emergency_decel": "2"}}' >"$work/ed.json"
expect 2 "emergencyDecel below decel does not export" -- "$CFCERT" sumo export "$work/ed.json"
expect 2 "nor an empty id" -- "$CFCERT" sumo export "$SPECS/sumo-krauss.json" --id ""
printf '{"model": "sumo-krauss", "parameters": {"alpha": {"min": 2, "max": 3}}}' >"$work/alpha-range.json"
expect 2 "another parameter's range does not export" -- "$CFCERT" sumo export "$work/alpha-range.json" --lane-speed 30
has "$work/err" "/parameters/alpha: expected one value (SUMO draws only the speed factor"

# Doubles overflow where the model is defined: the run stops, no NaN printed.
printf '{"model": {"name": "t", "update": "v + 0 * exp(1000 * z)"}, "dt": 0.5, "leader": {"type": "stationary"}, "simulation": {"v0": 20, "z0": 9.5, "T": 2}}' >"$work/nan.json"
expect 5 "a next speed that is not a finite double stops the run" -- "$CFCERT" simulate "$work/nan.json" --csv "$work/nan.csv" --json "$work/nan.out.json"
has "$work/out" "the next speed is not a finite double"
if grep -qi nan "$work/nan.csv"; then bad "no NaN in the CSV"; else ok; fi
has "$work/nan.out.json" '"reason": "overflow"'

# A trajectory leader: simulate only, its rows at k dt.
printf 't,x,v\n0,100,0\n1,100,0\n2,100,0\n' >"$work/lead.csv"
cat >"$work/traj.json" <<'JSON'
{"model": "sumo-idm", "dt": 1, "leader": {"type": "trajectory", "file": "lead.csv"}, "simulation": {"v0": 0, "z0": 50}}
JSON
expect 0 "behind a recorded leader" -- "$CFCERT" simulate "$work/traj.json" --csv "$work/traj.csv"
[ "$(wc -l <"$work/traj.csv")" -eq 4 ] && ok || bad "the run ends with the leader's record (3 rows and the header)"
expect 2 "rows not at k dt" -- "$CFCERT" simulate "$work/traj.json" --set dt=0.5
has "$work/err" "lead.csv: row 2: expected t = 0.5 s"
expect 2 "certify does not take a recorded leader" -- "$CFCERT" certify "$work/traj.json"
printf 't,x,v\n0,100,0\n1,abc,0\n' >"$work/lead.csv"
expect 2 "a leader's CSV with a bad number" -- "$CFCERT" simulate "$work/traj.json"
has "$work/err" "lead.csv: line 3, column x: expected a decimal number"

# audit: a CSV of two vehicles, one closing on the other.
cat >"$work/rec.csv" <<'CSV'
id,t,x,v,lane
a,0,100,0,l0
b,0,85,10,l0
a,1,100,0,l0
b,1,95,10,l0
a,2,100,0,l0
b,2,95,0,l0
CSV
expect 1 "an audit finds the violations in the recording" -- "$CFCERT" audit "$work/rec.csv" --spec "$SPECS/sumo-idm.json" --json "$work/audit.json"
has "$work/out" "minimum-time-gap  *violated  *1 of 1"
has "$work/out" "forward-travel  *kept"
has "$work/audit.json" '"margin": "-2.5"'
expect 1 "an audit's HTML report" -- "$CFCERT" audit "$work/rec.csv" --spec "$SPECS/sumo-idm.json" --report "$work/audit-report"
has "$work/audit-report/index.html" '<h2 id="minimum-time-gap">minimum-time-gap: the worst pair, b behind a'
has "$work/audit-report/index.html" 'worst margin -2.5 at t = 0 s'
has "$work/audit-report/audit.json" '"pairs_violating": 1'
expect 0 "and a principle the recording keeps" -- "$CFCERT" audit "$work/rec.csv" --spec "$SPECS/sumo-idm.json" --principle forward-travel
expect 2 "an audit needs the vehicles' parameters" -- "$CFCERT" audit "$work/rec.csv"
expect 2 "an objective is not audited" -- "$CFCERT" audit "$work/rec.csv" --spec "$SPECS/sumo-idm.json" --principle maximum-speed
printf '<fcd-export><timestep time="0"><vehicle id="F" pos="1" speed="1" lane="e_0"/><vehicle id="F" pos="2" speed="1" lane="e_0"/></timestep></fcd-export>' >"$work/dup.xml"
expect 2 "a vehicle twice in one step" -- "$CFCERT" audit "$work/dup.xml" --spec "$SPECS/sumo-idm.json"
has "$work/err" "dup.xml: /fcd-export/timestep\[1\]: .*vehicle F twice at t = 0 s"
printf '<fcd-export><timestep time="0"><vehicle id="F" pos="0x10" speed="1" lane="e_0"/></timestep></fcd-export>' >"$work/hex.xml"
expect 2 "a number that is not a plain decimal" -- "$CFCERT" audit "$work/hex.xml" --spec "$SPECS/sumo-idm.json"
has "$work/err" "hex.xml: /fcd-export/timestep\[1\]/vehicle\[1\]/@pos: expected a decimal number such as 12.5, got \"0x10\""
printf '<fcd-export></fcd-export>' >"$work/empty.xml"
expect 2 "a recording without vehicles" -- "$CFCERT" audit "$work/empty.xml" --spec "$SPECS/sumo-idm.json"
printf 'id,t,x,v,lane,leader\nL,0,20,0,a,\nF,0,12,0,a,F\n' >"$work/self.csv"
expect 2 "a vehicle led by itself" -- "$CFCERT" audit "$work/self.csv" --spec "$SPECS/sumo-idm.json"
has "$work/err" "F's leader F is itself"
printf 'id,t,x,v,lane,leader\nL,0,20,0,a,\nF,0,12,0,a,ZZ\n' >"$work/ghost.csv"
expect 2 "a leader not recorded" -- "$CFCERT" audit "$work/ghost.csv" --spec "$SPECS/sumo-idm.json"
has "$work/err" "F's leader ZZ is not recorded at t = 0 s"
printf 'id,t,x,v,lane,x\nL,0,20,0,a,1\n' >"$work/twice.csv"
expect 2 "a column named twice" -- "$CFCERT" audit "$work/twice.csv" --spec "$SPECS/sumo-idm.json"
printf 'id,t,x,v,lane\nL,0,20,0,a,9\n' >"$work/wide.csv"
expect 2 "a row wider than its header" -- "$CFCERT" audit "$work/wide.csv" --spec "$SPECS/sumo-idm.json"
printf '\xef\xbb\xbfid,t,x,v,lane\nL,0,20,0,a\n' >"$work/bom.csv"
expect 0 "a byte-order mark is skipped" -- "$CFCERT" audit "$work/bom.csv" --spec "$SPECS/sumo-idm.json"
cat >"$work/nested.rou.xml" <<'XML'
<routes>
  <vType id="c" speedDev="0"><carFollowing-IDM accel="1"/></vType>
  <vType id="d" carFollowModel="IDM"/>
  <vType id="d" carFollowModel="IDM" accel="2"/>
</routes>
XML
expect 0 "SUMO's older car-following element names the model and its parameters" -- "$CFCERT" sumo import "$work/nested.rou.xml" --vtype c
has "$work/out" '"alpha": "1"'
has "$work/out" '"model": "sumo-idm"'
expect 2 "two vTypes of one id" -- "$CFCERT" sumo import "$work/nested.rou.xml" --vtype d
has "$work/err" "expected one vType of that id"
printf '{"model": "sumo-idm", "dt": {"min": 0.2, "max": 0.4}, "parameters": {"stepping": 0.2}}' >"$work/steps-range.json"
expect 2 "a dt range over two sub-step counts" -- "$CFCERT" certify "$work/steps-range.json"
has "$work/err" "/dt: expected a step range within which SUMO runs one number of IDM sub-steps"
expect 2 "more than 4 sub-steps by --set is refused as by import" -- "$CFCERT" certify --no-progress --sumo "$SPECS/sumo/default.rou.xml#idm" --set stepping=0.1
has "$work/err" "/dt: expected a step that SUMO's IDM runs in at most 4 sub-steps (stepping 0.1 s gives 10), got 1"
expect 1 "and fits at the step --set dt= gives" -- "$CFCERT" certify --no-progress --sumo "$SPECS/sumo/default.rou.xml#idm" --set dt=0.1 --set stepping=0.1 --principle minimum-jam-spacing
printf '<routes><vType id="e" carFollowModel="IDM" decel="4.5" emergencyDecel="3"/></routes>' >"$work/emergency.rou.xml"
expect 2 "emergencyDecel below decel" -- "$CFCERT" sumo import "$work/emergency.rou.xml" --vtype e
expect 2 "the sub-step count is not set by hand" -- "$CFCERT" certify "$SPECS/sumo-idm.json" --set substeps=2
printf 'id,t,x,v,lane\na,1,0,0,l\na,0,0,0,l\n' >"$work/back.csv"
expect 2 "time going backward" -- "$CFCERT" audit "$work/back.csv" --spec "$SPECS/sumo-idm.json"
has "$work/err" "back.csv: line 3"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
