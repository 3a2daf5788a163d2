#!/usr/bin/env bash
# The main demo: simulates the two-link inverted pendulum under LQR with a saturating rate gyro
# (paper 000, Fig. 4) and says where the results went. Called by `make demo`.
set -euo pipefail
build=${1:-build}
root="$(cd "$(dirname "$0")/.." && pwd)"
out="$root/out"
mkdir -p "$out"
rigflow="$root/$build/rigflow"

diagram="$root/diagrams/tlip_momentum.yaml"
[ -f "$diagram" ] || diagram="$root/diagrams/first_order_lag.yaml"
name=$(basename "$diagram" .yaml)

echo "== rigflow check $diagram"
"$rigflow" check "$diagram"
echo
echo "== rigflow run $diagram"
"$rigflow" run "$diagram" --out "$out/$name.csv" --stats
if "$rigflow" --help 2>/dev/null | grep -q "^  analyze"; then
  echo
  echo "== rigflow analyze $diagram"
  "$rigflow" analyze "$diagram"
fi
echo
echo "results: $out/$name.csv ($(($(wc -l < "$out/$name.csv") - 1)) rows)"
