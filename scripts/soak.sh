#!/usr/bin/env bash
# The fault-injected soak of the rig path: `make soak MINUTES=N` runs it as
#   bash scripts/soak.sh --minutes N --build BUILD_DIR
# (`--seconds S` for shorter runs; the 30-second ctest `rig_soak_30s` uses that). The work and
# the scoring are in soak.py (docs/rig.md, "Soak"); this wrapper only turns minutes into seconds.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --minutes) args+=(--seconds "$(awk -v m="$2" 'BEGIN { print m * 60 }')"); shift 2 ;;
    *) args+=("$1"); shift ;;
  esac
done
exec python3 "$root/scripts/soak.py" "${args[@]}"
