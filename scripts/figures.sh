#!/usr/bin/env bash
# Regenerates docs/figures/: the paper's six-panel figures (IDM and simplified
# Gipps after Treiber's Figure 2, the BDA-Newell collision) and the phase
# diagrams of BA-Newell and BDA-Newell. Set CFCERT to use a given binary.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
if [ -z "${CFCERT:-}" ]; then
  "$root/scripts/build.sh"
  CFCERT="$root/build/cfcert"
fi
cd "$root"
out=docs/figures
mkdir -p "$out"
"$CFCERT" simulate specs/idm.json --figure "$out/idm-treiber-figure-2.svg" >/dev/null
"$CFCERT" simulate specs/gipps-simplified.json --figure "$out/gipps-simplified-treiber-figure-2.svg" >/dev/null
"$CFCERT" simulate specs/bda-newell.json --figure "$out/bda-newell-collision.svg" >/dev/null
"$CFCERT" phases specs/ba-newell.json --set dt=1 --z-max 80 --trace 30,55 --out "$out/ba-newell-phases.svg" >/dev/null
"$CFCERT" phases specs/bda-newell.json --set dt=1 --z-max 80 --trace 30,55 --out "$out/bda-newell-phases.svg" >/dev/null
ls "$out"
