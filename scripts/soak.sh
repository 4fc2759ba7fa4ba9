#!/usr/bin/env bash
# Soak: N random specs (default 200) through certify, check and replay
# (docs/testing.md); scripts/soak.py does the drawing and judging.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
if [ -z "${CFCERT:-}" ]; then
  "$root/scripts/build.sh"
  CFCERT="$root/build/cfcert"
fi
exec /usr/bin/python3 "$root/scripts/soak.py" "$CFCERT" "${1:-200}" "${2:-20261215}"
