#!/usr/bin/env bash
# proofs/: every certificate matches the schema, matches its spec and checks
# (scripts/proofs.sh --check); every spec matches the spec schema.
set -u
: "${CFCERT:?path to the cfcert binary}" "${ROOT:?the repository root}"
validate() { /usr/bin/python3 "$ROOT/tests/validate_json.py" "$@"; }
status=0
validate "$ROOT/specs/spec.schema.json" "$ROOT"/proofs/*/spec.json || status=1
validate "$ROOT/specs/certificate.schema.json" "$ROOT"/proofs/*/certificate.json || status=1
for d in "$ROOT"/proofs/*/; do
  for f in spec.json certificate.json README.md; do
    [ -f "$d$f" ] || { echo "FAIL: $d lacks $f"; status=1; }
  done
done
CFCERT="$CFCERT" "$ROOT/scripts/proofs.sh" --check || status=1
exit $status
