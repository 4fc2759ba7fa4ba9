#!/usr/bin/env bash
# Installs cfcert's build and test dependencies (Debian packages) when any is absent.
# python3-jsonschema: the command-line test validates reports and specs against specs/*.schema.json.
# libssl-dev: SHA-256 of specs in reports. chromium: the report test renders index.html headless.
# libpugixml-dev: SUMO's XML files. sumo: the SUMO interop test runs the real SUMO (docs/sumo.md).
set -euo pipefail
packages=(cmake g++ make libcgal-dev libgmp-dev libmpfr-dev libeigen3-dev
          nlohmann-json3-dev doctest-dev libcli11-dev libssl-dev libpugixml-dev python3 python3-jsonschema chromium sumo)
# `setup-deps.sh fuzz`: also clang and its compiler-rt (libFuzzer, the sanitizers' runtime).
[ "${1:-}" = fuzz ] && packages+=(clang libclang-rt-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
if [ "$(id -u)" -ne 0 ]; then
  echo "cfcert: missing Debian packages: ${missing[*]}" >&2
  echo "cfcert: run as root, or: sudo apt-get install ${missing[*]}" >&2
  exit 1
fi
echo "cfcert: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
