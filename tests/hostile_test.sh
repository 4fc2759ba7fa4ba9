#!/usr/bin/env bash
# Hostile input and outputs, end to end: malformed, huge and inconsistent
# specs and certificates, outputs that are inputs or devices, signals.
source "$(dirname "$0")/harness.sh"

# What the cases below tamper with: a certify report with a counterexample,
# and Lemma 3.1's certificate.
expect 1 "certify BDA-Newell" -- "$CFCERT" certify "$SPECS/bda-newell.json" --principle comfort-jam-spacing --json "$work/bda.json"
expect 0 "certificate of Lemma 3.1" -- "$CFCERT" certify "$SPECS/newell-lemma-3-1.json" --certificate "$work/l31.cert.json"

# Hostile input: each is exit 2 with the file, the JSON path and what was expected.
python3 -c "print('[' * 100000 + ']' * 100000)" >"$work/deep.json"
expect 2 "JSON nested 10^5 deep" -- "$CFCERT" certify "$work/deep.json"
has "$work/err" "deep.json: expected valid JSON, got at most 256 nested arrays and objects"
printf '{"model": "newell", "dt": 1e400}' >"$work/e400.json"
expect 2 "a literal past any double, read exactly, then range-checked" -- "$CFCERT" certify "$work/e400.json"
has "$work/err" "e400.json: /dt: expected a number in (0, 100\] s, got 1000000000"
python3 -c "print('{\"model\": \"newell\", \"dt\": ' + '9' * 5000 + '}')" >"$work/digits.json"
expect 2 "a 5000-digit literal" -- "$CFCERT" certify "$work/digits.json"
has "$work/err" "digits.json: /dt: expected a number in (0, 100\] s, got 9999.*(5000 characters)"
printf '{"model": "newell", "dt": 1e99999}' >"$work/e5.json"
expect 2 "an exponent of five digits" -- "$CFCERT" certify "$work/e5.json"
has "$work/err" "e5.json: /dt: expected a number whose exponent has at most 4 digits, got 1e99999"
printf '{"model": "newell", "dt": 1e-400}' >"$work/tiny.json"
expect 2 "a tiny dt is blamed on dt" -- "$CFCERT" simulate "$work/tiny.json"
has "$work/err" "tiny.json: /dt: expected T / dt at most 1e9 steps"
expect 2 "a folder as the spec" -- "$CFCERT" certify "$work"
has "$work/err" "expected a file, got a directory"
expect 2 "an option error in the documented form" -- "$CFCERT" certify "$SPECS/newell.json" --threads -1
has "$work/err" "^cfcert: error: command line: --threads"
expect 2 "a time limit of NaN" -- "$CFCERT" certify "$SPECS/newell.json" --time-limit nan
has "$work/err" "command line: --time-limit: a finite number"
python3 -c "print('{\"model\": \"newell\", \"' + 'k' * 1000000 + '\": 1}')" >"$work/longkey.json"
expect 2 "a megabyte key is named, cut short" -- "$CFCERT" certify "$work/longkey.json"
[ "$(wc -c <"$work/err")" -lt 2000 ] && ok || bad "the error repeats the whole key ($(wc -c <"$work/err") bytes)"
printf '{"model": "newell", "leader": {"type": "stationary", "speed": 3}}' >"$work/stspeed.json"
expect 2 "a stationary leader with a speed" -- "$CFCERT" certify "$work/stspeed.json"
has "$work/err" "stspeed.json: /leader/speed: expected no speed for a stationary leader"
expect 2 "--set leader_speed behind a stationary leader" -- "$CFCERT" simulate --model newell --set leader_speed=5
printf '{"model": "newell", "leader": {"type": "stationary", "decel": 1}}' >"$work/stdecel.json"
expect 2 "a stationary leader with a decel" -- "$CFCERT" certify "$work/stdecel.json"
printf '{"model": "idm", "simulation": {"dawdle": 0.5}}' >"$work/dawdle.json"
expect 2 "dawdling for a model without it" -- "$CFCERT" simulate "$work/dawdle.json"
has "$work/err" "dawdle.json: /simulation/dawdle: expected no dawdle (or --set dawdle) for idm"
expect 2 "--set dawdle for a model without it" -- "$CFCERT" simulate --model idm --set dawdle=0.5
printf '{"model": "idm", "domain": {"dawdle": {"min": 0, "max": 1}}}' >"$work/dawdled.json"
expect 2 "a dawdle range for a model without it" -- "$CFCERT" certify "$work/dawdled.json"
printf '{"model": "idm", "initial": {"type": "box", "v": 0, "z": 50, "v_leader": 3}}' >"$work/vlst.json"
expect 2 "initial leader speeds behind a stationary leader" -- "$CFCERT" certify "$work/vlst.json"
has "$work/err" "vlst.json: /initial/v_leader: expected no leader speed behind a stationary leader"
printf '{"model": "idm", "leader": {"type": "constant", "speed": 20}, "domain": {"v_leader": {"min": 0, "max": 30}}, "initial": {"type": "box", "v": 20, "z": 50, "v_leader": 25}}' >"$work/vlc.json"
expect 2 "a constant leader at 20 with initial leader speed 25" -- "$CFCERT" certify "$work/vlc.json"
has "$work/err" "vlc.json: /initial/v_leader: expected leader speeds that include the constant leader's own, 20 m/s, got \[25, 25\]"
printf '{"model": "newell", "initial": {"type": "box", "v": 0, "z": 5000}}' >"$work/farinit2.json"
expect 2 "matrix on an initial set outside the domain" -- "$CFCERT" matrix "$work/farinit2.json"
has "$work/err" "farinit2.json: /initial/z: expected spacings inside the domain's z"
# Replay of malformed counterexamples: bad input, not "NOT confirmed".
python3 -c "
import json, sys
r = json.load(open(sys.argv[1])); cx = r['principles'][0]['one_step']['counterexample']
bad = dict(cx); bad['premises'] = ['bounded-jerk']; json.dump(bad, open(sys.argv[2], 'w'))
bad = dict(cx); bad['leader'] = {'type': 'braking', 'decel': '-1'}; json.dump(bad, open(sys.argv[3], 'w'))
" "$work/bda.json" "$work/cx-noform.json" "$work/cx-decel.json"
expect 2 "replay: a premise without a form" -- "$CFCERT" replay "$work/cx-noform.json"
has "$work/err" "/premises/0: expected a principle usable as a premise"
expect 2 "replay: a leader braking at -1" -- "$CFCERT" replay "$work/cx-decel.json"
has "$work/err" "/leader/decel: expected a number in (0, 1000\], got -1"
# Certificates that prove less than they claim, or than the spec asks.
python3 -c "
import json, sys
c = json.load(open(sys.argv[1])); c['principles'] = []; json.dump(c, open(sys.argv[2], 'w'))
" "$work/l31.cert.json" "$work/nothing.cert.json"
expect 6 "a certificate of no principle" -- "$CFCERT" check "$work/nothing.cert.json"
has "$work/out" "the certificate proves nothing"
expect 6 "... against a diagram's spec too" -- "$CFCERT" check "$work/nothing.cert.json" --spec "$ROOT_DIR/proofs/lemma-3-2-newell-diagram/spec.json"
has "$work/out" "the certificate proves nothing"
expect 6 "a principle's certificate is not a diagram spec's proof" -- "$CFCERT" check "$work/l31.cert.json" --spec "$ROOT_DIR/proofs/lemma-3-2-newell-diagram/spec.json"
expect 0 "a diagram certificate of [7, 8] only" -- "$CFCERT" diagram "$ROOT_DIR/proofs/gipps-diagram/spec.json" --z-max 8 --certificate "$work/d8.cert.json"
expect 6 "... is not the proof of [7, 200]" -- "$CFCERT" check "$work/d8.cert.json" --spec "$ROOT_DIR/proofs/gipps-diagram/spec.json"
has "$work/out" "the fundamental diagram is proved for z in \[7, 8\] m, not for all of \[7, 200\] m"
python3 -c "
import json, sys
c = json.load(open(sys.argv[1]))
for p in c['principles']:
    p['problem']['constraints'] = []
    p['principle'] = 'maximum-speed'
json.dump(c, open(sys.argv[2], 'w'))
" "$work/l31.cert.json" "$work/maxspeed.cert.json"
expect 2 "maximum speed against no constraint" -- "$CFCERT" check "$work/maxspeed.cert.json"
has "$work/err" "/constraints: expected at least one constraint for maximum-speed"
# Forged grid certificates (found by review): a 70-level chain of splits
# whose fine-cell count overflowed the checker's index, so that W's cells
# had no successors (accepted), or the index was out of range (a crash).
DATA="$(dirname "$0")/data"
expect 6 "a grid tree split 70 deep" -- "$CFCERT" check "$DATA/forged-deep-grid.cert.json" --spec "$SPECS/idm-all-time.json" --partial
has "$work/out" "the tree splits too deep"
expect 6 "a grid whose cell count overflows" -- "$CFCERT" check "$DATA/forged-overflow-grid.cert.json"
has "$work/out" "the tree splits too deep"
printf '{"model": "idm", "parameters": {"zeta": 7, "zeta_min": 5, "tau": 1.6, "mu": 30, "alpha": 0.73, "beta": 1.67, "delta": 4}, "principle": "forward-travel", "obligation": "defined", "step": 3, "dt": "0.1", "T": "1", "v0": "0", "z0": "50", "leader": {"type": "stationary"}}' >"$work/replay-defined.json"
expect 2 "replay: an obligation the principle lacks" -- "$CFCERT" replay "$work/replay-defined.json"
has "$work/err" "/obligation: expected an obligation of forward-travel"
sed 's/"obligation": "defined"/"obligation": "speed", "dawdle": "0.5"/' "$work/replay-defined.json" >"$work/replay-dawdle.json"
expect 2 "replay: dawdling for a model without it" -- "$CFCERT" replay "$work/replay-dawdle.json"
sed 's/"zeta_min": 5/"zeta_min": 8/; s/"obligation": "defined"/"obligation": "speed"/' "$work/replay-defined.json" >"$work/replay-zeta.json"
expect 2 "replay: zeta_min above zeta" -- "$CFCERT" replay "$work/replay-zeta.json"
has "$work/err" "/parameters/zeta_min: expected zeta_min <= zeta"

# Replay trusts nothing a report says: a counterexample whose claims were
# changed is NOT confirmed (each disagreement named), and a violated verdict
# without its counterexample is bad input.
"$CFCERT" certify "$SPECS/newell.json" --principle forward-travel --json "$work/ft.json" >/dev/null 2>&1
expect 0 "replay: the report as written" -- "$CFCERT" replay "$work/ft.json"
tamper() {  # tamper NAME PYTHON-STATEMENT-ON-cx
  /usr/bin/python3 -c '
import json, sys
r = json.load(open(sys.argv[1])); cx = r["principles"][0]["one_step"]["counterexample"]
exec(sys.argv[3])
json.dump(r, open(sys.argv[2], "w"))' "$work/ft.json" "$work/$1.json" "$2"
}
tamper lhs 'cx["values"]["lhs"] = {"exact": "5", "decimal": "5"}'
expect 1 "replay: a changed lhs" -- "$CFCERT" replay "$work/lhs.json"
has "$work/out" "but the report is wrong: lhs is -4.375, not 5"
tamper relation 'cx["relation"] = "<="'
expect 1 "replay: a changed relation" -- "$CFCERT" replay "$work/relation.json"
has "$work/out" "the relation is >=, not <="
tamper margin 'cx["values"]["margin"] = {"exact": "4.375", "decimal": "4.375"}'
expect 1 "replay: a changed margin" -- "$CFCERT" replay "$work/margin.json"
tamper decimal 'cx["values"]["lhs"]["decimal"] = "7"'
expect 1 "replay: a decimal that is not its exact value" -- "$CFCERT" replay "$work/decimal.json"
tamper formula 'cx["formula"] = "v(t+e) <= 0"'
expect 1 "replay: a changed formula" -- "$CFCERT" replay "$work/formula.json"
tamper holds 'cx["point"]["z"] = {"exact": "7", "decimal": "7"}'
expect 1 "replay: a point that does not violate" -- "$CFCERT" replay "$work/holds.json"
has "$work/out" "v(t+e) >= 0 holds: left 0 >= right 0"
tamper nocx 'del r["principles"][0]["one_step"]["counterexample"]'
expect 2 "replay: a violated verdict without its counterexample" -- "$CFCERT" replay "$work/nocx.json"
has "$work/err" "/principles/0/one_step/counterexample: expected the counterexample of the violated verdict"
tamper eneg 'cx["point"]["e"] = {"exact": "-0.001", "decimal": "-0.001"}'
expect 2 "replay: a negative step" -- "$CFCERT" replay "$work/eneg.json"
# For all time: the violation object's own claims are compared too.
"$CFCERT" certify "$SPECS/bda-newell-all-time.json" --principle comfort-jam-spacing --json "$work/at.json" >/dev/null 2>&1
/usr/bin/python3 -c '
import json, sys
r = json.load(open(sys.argv[1])); v = r["principles"][0]["all_time"]["violation"]
v["step"] = 5; v["relation"] = "<="
json.dump(r, open(sys.argv[2], "w"))' "$work/at.json" "$work/at-bad.json"
expect 1 "replay: a trace whose violation object was changed" -- "$CFCERT" replay "$work/at-bad.json"
has "$work/out" "its step is 5, its replay's"
has "$work/out" "the relation is >=, not <="

# Two specs of one name write the same outputs: refused before any run.
mkdir -p "$work/a" "$work/b" "$work/outs"
cp "$SPECS/newell.json" "$work/a/x.json"; cp "$SPECS/ba-newell.json" "$work/b/x.json"
expect 2 "two specs of one name with --json DIR" -- "$CFCERT" certify "$work/a/x.json" "$work/b/x.json" --json "$work/outs"
has "$work/err" "are both x"
[ -z "$(ls "$work/outs")" ] && ok || bad "outputs were written before the refusal"
# A name with a newline and a control byte: the JUnit XML reads it back.
nl="$work/nl"$'\n'"na"$'\x01'"me.json"
cp "$SPECS/newell-lemma-3-1.json" "$nl"
expect 0 "a spec name with a newline" -- "$CFCERT" certify "$nl" --principle speed-limit --junit "$work/nl.xml"
expect 0 "its JUnit attributes keep the newline, the control byte marked" -- /usr/bin/python3 -c '
import sys, xml.etree.ElementTree as ET
suite = ET.parse(sys.argv[1]).getroot().find("testsuite")
assert "\n" in suite.get("name") and "\ufffd" in suite.get("name"), repr(suite.get("name"))
case = suite.find("testcase")
assert case.get("classname") == "cfcert.nl_na_me", case.get("classname")
' "$work/nl.xml"
# equilibria without a stop still writes its JSON.
expect 3 "equilibria: no isolated stop" -- "$CFCERT" equilibria "$SPECS/krauss.json" --json "$work/kr.json"
has "$work/kr.json" '"reason": "no isolated stop'

# Unknown commands and options are named, with the nearest command.
expect 2 "a misspelt command" -- "$CFCERT" certfy "$SPECS/newell.json"
has "$work/err" "^cfcert: error: command line: unknown command certfy; did you mean certify?"
expect 2 "an unknown command" -- "$CFCERT" frobnicate
has "$work/err" "unknown command frobnicate; the commands are models, simulate"
expect 2 "an option before any command" -- "$CFCERT" --bogus
has "$work/err" "^cfcert: error: command line: unknown option --bogus"
expect 2 "version as a command" -- "$CFCERT" version
has "$work/err" "^cfcert: error: command line: unknown command version; did you mean --version?"
# Every error a command-line mistake makes has the one form.
for args in "certify --bogus" "phases $SPECS/newell.json" "check" "simulate --model nope" "certify $SPECS/newell.json --threads -1"; do
  # shellcheck disable=SC2086
  "$CFCERT" $args >"$work/out" 2>"$work/err"
  rc=$?
  [ $rc -eq 2 ] && ok || bad "cfcert $args: exit $rc, expected 2"
  head -1 "$work/err" | grep -q "^cfcert: error: command line: " && ok || bad "cfcert $args: the error is not in the one form: $(head -1 "$work/err")"
done

# Outputs: never an input, never one file twice, never a device or a
# read-only file; through a symbolic link; whole or not at all.
expect 2 "the same file for two outputs" -- "$CFCERT" simulate --model newell --json "$work/twice" --csv "$work/twice"
has "$work/err" "command line: --csv: expected an output that is not the output of --json"
[ ! -e "$work/twice" ] && ok || bad "a refused output was written"
expect 2 "a report and a certificate in one file" -- "$CFCERT" certify "$SPECS/newell.json" --json "$work/one" --certificate "$work/one"
cp "$SPECS/newell.json" "$work/input.json"
expect 2 "an output that is the input" -- "$CFCERT" simulate "$work/input.json" --json "$work/input.json"
has "$work/err" "expected an output that is not the input"
cmp -s "$SPECS/newell.json" "$work/input.json" && ok || bad "the input spec was changed"
expect 2 "a device as output" -- "$CFCERT" simulate --model newell --json /dev/null
has "$work/err" "not a regular file"
printf 'keep' >"$work/readonly.json"; chmod 444 "$work/readonly.json"
expect 2 "a read-only output" -- "$CFCERT" simulate --model newell --json "$work/readonly.json"
[ "$(cat "$work/readonly.json")" = keep ] && ok || bad "a read-only file was replaced"
printf '{}' >"$work/target.json"; ln -sf "$work/target.json" "$work/link.json"
expect 0 "an output through a symbolic link" -- "$CFCERT" simulate --model newell --json "$work/link.json"
[ -L "$work/link.json" ] && ok || bad "the link was replaced by a file"
has "$work/target.json" '"command": "simulate"'
mkdir -p "$work/foreign"; printf 'theirs' >"$work/foreign/index.html"
expect 4 "a folder with someone else's index.html" -- "$CFCERT" certify "$SPECS/newell.json" --principle speed-limit --report "$work/foreign"
[ "$(cat "$work/foreign/index.html")" = theirs ] && ok || bad "a foreign folder was replaced"
expect 0 "a report" -- "$CFCERT" certify "$SPECS/newell.json" --principle speed-limit --report "$work/rep"
expect 1 "a report replacing an earlier one" -- "$CFCERT" certify "$SPECS/newell.json" --principle forward-travel --report "$work/rep"
has "$work/rep/index.html" "forward-travel"
[ -z "$(ls -d "$work"/rep.* 2>/dev/null)" ] && ok || bad "a temporary report folder was left behind"
# SIGINT during a long run removes its temporary.
"$CFCERT" simulate --model newell --set dt=0.001 --set T=100000 --arithmetic exact --csv "$work/long.csv" >/dev/null 2>&1 &
pid=$!
for _ in $(seq 50); do ls "$work"/long.csv.tmp.* >/dev/null 2>&1 && break; sleep 0.1; done
kill -INT "$pid"; wait "$pid"; rc=$?
[ "$rc" -eq 130 ] && ok || bad "SIGINT: exit $rc, expected 130"
[ -z "$(ls "$work"/long.csv* 2>/dev/null)" ] && ok || bad "SIGINT left $(ls "$work"/long.csv*)"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
