#!/usr/bin/env bash
# docs/figures/: the paper's six-panel figures (IDM and simplified Gipps after
# Treiber's Figure 2, the BDA-Newell collision) and the phase diagrams of
# BA-Newell and BDA-Newell, as the tool draws them now.
#   scripts/figures.sh          regenerates them
#   scripts/figures.sh --check  regenerates into a scratch folder and fails,
#                               naming each one, when docs/figures differs
# Set CFCERT to use a given binary instead of building.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
if [ -z "${CFCERT:-}" ]; then
  "$root/scripts/build.sh"
  CFCERT="$root/build/cfcert"
fi
cd "$root"
mode=${1:-make}
out=docs/figures
if [ "$mode" = --check ]; then
  out=$(mktemp -d)
  trap 'rm -rf "$out"' EXIT
fi
mkdir -p "$out"
"$CFCERT" simulate specs/idm.json --figure "$out/idm-treiber-figure-2.svg" >/dev/null
"$CFCERT" simulate specs/gipps-simplified.json --figure "$out/gipps-simplified-treiber-figure-2.svg" >/dev/null
"$CFCERT" simulate specs/bda-newell.json --figure "$out/bda-newell-collision.svg" >/dev/null
"$CFCERT" phases specs/ba-newell.json --set dt=1 --z-max 80 --trace 30,55 --out "$out/ba-newell-phases.svg" >/dev/null
"$CFCERT" phases specs/bda-newell.json --set dt=1 --z-max 80 --trace 30,55 --out "$out/bda-newell-phases.svg" >/dev/null
if [ "$mode" != --check ]; then
  ls "$out"
  exit 0
fi
status=0
for f in "$out"/*.svg; do
  name=$(basename "$f")
  if ! cmp -s "$f" "docs/figures/$name"; then
    echo "docs/figures/$name is not what the tool draws now; regenerate with scripts/figures.sh"
    status=1
  fi
done
for f in docs/figures/*.svg; do
  [ -e "$out/$(basename "$f")" ] || { echo "$f is no longer drawn by scripts/figures.sh"; status=1; }
done
[ $status -eq 0 ] && echo "docs/figures: current"
exit $status
