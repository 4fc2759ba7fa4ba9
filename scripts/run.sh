#!/usr/bin/env bash
# Builds cfcert if needed and runs it with the given arguments.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/build.sh"
exec "$root/build/cfcert" "$@"
