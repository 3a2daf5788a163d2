#!/usr/bin/env bash
# The main demo: the two-link inverted pendulum balanced by LQR with a saturating rate gyro
# (paper 000, Fig. 4). Checks and simulates the diagram, prints the LQR, describing-function and
# switching analysis, and says where the results went. Called by `make demo`.
set -euo pipefail
build=${1:-build}
root="$(cd "$(dirname "$0")/.." && pwd)"
out="$root/out"
mkdir -p "$out"
rigflow="$root/$build/rigflow"
diagram="$root/diagrams/tlip_momentum.yaml"

echo "== rigflow check diagrams/tlip_momentum.yaml"
"$rigflow" check "$diagram"
echo
echo "== rigflow run diagrams/tlip_momentum.yaml"
"$rigflow" run "$diagram" --out "$out/tlip_momentum.csv" --stats
echo
echo "== rigflow analyze diagrams/tlip_momentum.yaml"
"$rigflow" analyze "$diagram" --nyquist-csv "$out/tlip_nyquist.csv"
echo
echo "== rigflow plot out/tlip_momentum.csv"
mkdir -p "$out/demo"
"$rigflow" plot "$out/tlip_momentum.csv" -o "$out/demo/tlip.png" \
  --signals 'plant.x[0],plant.x[2],gyro.out,controller.u' --subplots \
  --title 'Two-link inverted pendulum, momentum balancing (paper 000, Fig. 4 loop)'
echo
echo "results: $out/tlip_momentum.csv ($(($(wc -l < "$out/tlip_momentum.csv") - 1)) rows), Nyquist locus: $out/tlip_nyquist.csv"
echo "plot of the pendulum run: $out/demo/tlip.png"
