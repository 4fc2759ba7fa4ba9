#!/usr/bin/env bash
# The certificates of proofs/: `scripts/proofs.sh` regenerates every one
# from its spec; `scripts/proofs.sh --check` checks every one against its
# spec (what CI runs). Set CFCERT to use a given binary instead of building.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
if [ -z "${CFCERT:-}" ]; then
  "$root/scripts/build.sh"
  CFCERT="$root/build/cfcert"
fi
cd "$root"
mode=${1:-make}
# proof folder, then the command that proves it (run from the repository root).
proofs=(
  "lemma-3-1-newell|certify"
  "lemma-3-1-every-parameter|certify"
  "lemma-3-2-newell-diagram|diagram"
  "lemma-3-3-ba-newell|certify"
  "lemma-3-4-ba-newell-diagram|diagram"
  "gipps-simplified-diagram|diagram"
  "gipps-diagram|diagram"
  "gipps-simplified-stationary|certify"
  "gipps-simplified-deceleration|certify"
  "bda-newell-beta-threshold|certify"
  "bda-newell-beta-range|certify"
  "idm-minimum-jam-spacing|certify"
  "idm-minimum-time-gap|certify"
  "idm-stop-band|certify"
  "projected-braking-all-time|certify"
  "gipps-all-time|certify"
  "bda-newell-through-collision|certify"
  "idm-line|certify"
  "idm-treiber-range|certify"
)
status=0
for entry in "${proofs[@]}"; do
  dir=proofs/${entry%%|*}
  read -r -a command <<<"${entry#*|}"
  case $mode in
    make)
      # A spec may also hold verdicts that are not certified (exit 1 or 3):
      # the certificate proves the certified ones.
      rc=0
      "$CFCERT" "${command[0]}" "$dir/spec.json" "${command[@]:1}" --certificate "$dir/certificate.json" >/dev/null || rc=$?
      case $rc in 0|1|3) echo "made $dir/certificate.json" ;; *) echo "FAILED $dir (exit $rc)"; exit "$rc" ;; esac
      ;;
    --check)
      # Against its spec, which must be proved whole (check's default).
      if "$CFCERT" check "$dir/certificate.json" --spec "$dir/spec.json" >"$dir/.check.out" 2>&1; then
        echo "valid    $dir"
      else
        echo "REJECTED $dir:"; cat "$dir/.check.out"; status=1
      fi
      rm -f "$dir/.check.out"
      ;;
    *) echo "usage: scripts/proofs.sh [--check]" >&2; exit 2 ;;
  esac
done
exit $status
