#!/usr/bin/env bash
# cfcert audit's throughput on SUMO's own output: SUMO drives 1000 vehicles
# (its default IDM vType, random speed factors) for one hour on a 120 km
# one-lane road, writing its FCD output; cfcert audits that file. Prints the
# vehicle-steps, SUMO's time to produce the file and cfcert's to audit it.
# Usage: cfcert_bench_audit [VEHICLES] [SECONDS]   (defaults 1000, 3600)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
cfcert=${CFCERT:-$here/../cfcert}
vehicles=${1:-1000}
duration=${2:-3600}
# SUMO warns on every run without SUMO_HOME; Debian installs it here.
[ -z "${SUMO_HOME:-}" ] && [ -d /usr/share/sumo ] && export SUMO_HOME=/usr/share/sumo
for tool in sumo netconvert; do
  command -v "$tool" >/dev/null || { echo "needs $tool (Debian package sumo)"; exit 0; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat >"$work/n.nod.xml" <<'XML'
<nodes><node id="a" x="0" y="0"/><node id="b" x="120000" y="0"/></nodes>
XML
cat >"$work/n.edg.xml" <<'XML'
<edges><edge id="r" from="a" to="b" numLanes="1" speed="30"/></edges>
XML
netconvert -n "$work/n.nod.xml" -e "$work/n.edg.xml" -o "$work/net.xml" >/dev/null 2>&1
{
  echo '<routes>'
  echo '  <vType id="idm" carFollowModel="IDM"/>'
  echo '  <route id="rt" edges="r"/>'
  echo "  <flow id=\"f\" type=\"idm\" route=\"rt\" begin=\"0\" end=\"$duration\" number=\"$vehicles\" departSpeed=\"max\"/>"
  echo '</routes>'
} >"$work/r.rou.xml"
start=$(date +%s.%N)
sumo -n "$work/net.xml" -r "$work/r.rou.xml" --end "$duration" --fcd-output "$work/fcd.xml" --precision 6 \
  --no-step-log --no-warnings --seed 1
mid=$(date +%s.%N)
"$cfcert" audit "$work/fcd.xml" --sumo "$work/r.rou.xml#idm" --set mu=30 --json "$work/audit.json" >"$work/audit.txt" 2>/dev/null || true
end=$(date +%s.%N)
steps=$(python3 -c "import json; print(json.load(open('$work/audit.json'))['vehicle_steps'])")
size=$(du -m "$work/fcd.xml" | cut -f1)
awk -v s="$start" -v m="$mid" -v e="$end" -v n="$steps" -v mb="$size" -v veh="$vehicles" -v d="$duration" 'BEGIN {
  printf "%d vehicles over %d s: %d vehicle-steps, FCD file %d MB\n", veh, d, n, mb
  printf "SUMO produced it in %.1f s (%.0f vehicle-steps/s)\n", m - s, n / (m - s)
  printf "cfcert audit read and checked it in %.1f s (%.0f vehicle-steps/s): %.1fx SUMO\n", e - m, n / (e - m), (m - s) / (e - m)
}'
sed -n '2,12p' "$work/audit.txt"
