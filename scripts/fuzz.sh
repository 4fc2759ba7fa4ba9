#!/usr/bin/env bash
# Fuzzes the parsers with libFuzzer under AddressSanitizer and
# UndefinedBehaviorSanitizer: `scripts/fuzz.sh [SECONDS]` (default 60 per
# target; CI runs 60, docs/testing.md gives a longer run). Builds with clang
# into build-sanitize/ (scripts/sanitized-build.sh), seeds each target from specs/ and proofs/, runs two
# targets at a time, and fails on any crash, leak, undefined behaviour or
# timeout (the input is kept in build-sanitize/artifacts/).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-60}
"$root/scripts/sanitized-build.sh" fuzz_spec fuzz_certificate fuzz_number fuzz_formula fuzz_sumo
build="$root/build-sanitize"
mkdir -p "$build/artifacts"
seed() {  # target, then its seed files
  local dir="$build/corpus/$1"; shift
  mkdir -p "$dir"
  cp "$@" "$dir/" 2>/dev/null || true
  echo "$dir"
}
spec_corpus=$(seed fuzz_spec "$root"/specs/[!c]*.json "$root"/proofs/*/spec.json)
cert_corpus=$(seed fuzz_certificate "$root"/proofs/*/certificate.json)
number_corpus="$build/corpus/fuzz_number"
mkdir -p "$number_corpus"
for n in 0 7 -1.5 0.73 100/3 1e400 1e-400 9e9999 12345678901234567890123 "\"1/3\""; do
  printf '%s' "$n" >"$number_corpus/$(printf '%s' "$n" | md5sum | cut -c1-8)"
done
formula_corpus="$build/corpus/fuzz_formula"
mkdir -p "$formula_corpus"
for f in "min(mu, (z - zeta) / tau)" "max(0, v + e * min(k, max(-3, g)))" "v + e * k * (6.75 + 7.91 * tanh(0.13 * g - 1.57) - v)" \
         "if(v < 10 and not z >= 3, log(z) / (z - 30), sqrt(g) - eta ^ -2)" "exp(v) ^ 64 - abs(v_L - v)"; do
  printf '%s' "$f" >"$formula_corpus/$(printf '%s' "$f" | md5sum | cut -c1-8)"
done
sumo_corpus="$build/corpus/fuzz_sumo"
mkdir -p "$sumo_corpus"
{ printf '\0'; cat "$root/specs/sumo/default.rou.xml" | sed 's/id="idm"/id="a"/'; } >"$sumo_corpus/vtype"
printf '\1<fcd-export><timestep time="0.00"><vehicle id="f" pos="5.0" speed="0.0" lane="r_0"/><vehicle id="l" pos="50" speed="1" lane="r_0"/></timestep><timestep time="1.00"><vehicle id="f" pos="6" speed="1" lane="r_0"/></timestep></fcd-export>' >"$sumo_corpus/fcd"
printf '\2id,t,x,v,lane\na,0,100,0,l0\nb,0,85,10,l0\na,1,100,0,l0\nb,1,95,10,l0\n' >"$sumo_corpus/csv"
printf '\3t,x,v\n0,100,0\n1,100.5,0.5\n' >"$sumo_corpus/lead"
run() {  # target corpus
  "$build/fuzz/$1" "$2" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
    -artifact_prefix="$build/artifacts/$1-" -print_final_stats=1 >"$build/$1.log" 2>&1
}
status=0
run fuzz_spec "$spec_corpus" & a=$!
run fuzz_certificate "$cert_corpus" & b=$!
wait $a || status=1
wait $b || status=1
run fuzz_number "$number_corpus" & a=$!
run fuzz_formula "$formula_corpus" & b=$!
wait $a || status=1
wait $b || status=1
run fuzz_sumo "$sumo_corpus" || status=1
for t in fuzz_spec fuzz_certificate fuzz_number fuzz_formula fuzz_sumo; do
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$build/$t.log" | grep -o '[0-9]*$' || echo "?")
  if grep -qE 'ERROR: (AddressSanitizer|libFuzzer)|runtime error|SUMMARY: UndefinedBehaviorSanitizer' "$build/$t.log"; then
    echo "fuzz: $t FAILED after $runs runs:"; tail -30 "$build/$t.log"; status=1
  else
    echo "fuzz: $t clean, $runs runs in $seconds s"
  fi
done
[ $status -eq 0 ] && echo "5 passed, 0 failed" || echo "fuzz: failures (see above)"
exit $status
