#!/usr/bin/env bash
# The papers' figures, as a user would make them: the rigflow commands write the data
# (OUT/data/), figure_maker draws each figure into OUT/ as PNG, SVG and the CSV of its series.
#   examples/figures/make_figures.sh [--build DIR] [--out DIR] [--quick]
# --quick: the region-of-attraction sweep on a 5 x 5 grid instead of 21 x 21 (the tests use it).
set -euo pipefail

root=$(cd "$(dirname "$0")/../.." && pwd)
build=$root/build
out=$root/figures
quick=0
while [[ $# -gt 0 ]]; do
  case $1 in
    --build) build=$(cd "$2" && pwd); shift 2 ;;
    --out) out=$2; shift 2 ;;
    --quick) quick=1; shift ;;
    *) echo "usage: $0 [--build DIR] [--out DIR] [--quick]" >&2; exit 2 ;;
  esac
done
rigflow=$build/rigflow
maker=$build/examples/figure_maker
for program in "$rigflow" "$maker"; do
  [[ -x $program ]] || { echo "error: $program not built (make build)" >&2; exit 1; }
done
mkdir -p "$out/data"
out=$(cd "$out" && pwd)  # absolute: the commands below run from the source root
data=$out/data
cd "$root"

# Paper 000: the Nyquist locus of equation (9) and alpha_min, with the matrices as printed.
"$rigflow" analyze diagrams/tlip_printed_matrices.yaml --json --nyquist-csv "$data/nyquist.csv" >"$data/analyze.json"
"$maker" nyquist "$out/paper000_fig5_nyquist" "$data/analyze.json" "$data/nyquist.csv"

# Paper 000: the switching experiment (push, centre of mass over the edge, momentum LQR).
"$rigflow" run diagrams/tlip_switching.yaml --out "$data/tlip_switching.csv" >/dev/null
"$maker" tlip_states "$out/paper000_fig7_states" "$data/tlip_switching.csv"

# Paper 000: the region of attraction, with equation (19)'s boundary from the analysis above.
region=diagrams/sweeps/tlip_region.yaml
if [[ $quick == 1 ]]; then
  region=$data/tlip_region_quick.yaml
  sed -e 's/count: 21/count: 5/' -e "s|diagram: ../tlip_momentum.yaml|diagram: $root/diagrams/tlip_momentum.yaml|" \
    diagrams/sweeps/tlip_region.yaml >"$region"
fi
"$rigflow" sweep "$region" --threads 2 --out "$data/tlip_region.csv" >/dev/null
"$maker" region "$out/paper000_region_of_attraction" "$data/tlip_region.csv" "$data/analyze.json"

# Paper 002: steady turns at R = 5 m, 6 m/s (steps 1-2 of Fig. 2 over the lean angle).
"$rigflow" trim diagrams/bicycle_free.yaml --block bike --turn-radius 5 --speed 6 \
  --sweep "$data/turn_sweep.csv" --sweep-to 40 --sweep-step 1 >/dev/null
"$maker" steer_lean "$out/paper002_fig4_steer_lean" "$data/turn_sweep.csv"
"$maker" lean_torque "$out/paper002_fig5_lean_torque" "$data/turn_sweep.csv"

# Paper 002: the turn under the turning LQ and under the straight-running LQ.
"$rigflow" run diagrams/bicycle_turn_lq.yaml --out "$data/bicycle_turn_lq.csv" >/dev/null
"$rigflow" run diagrams/bicycle_straight_lq.yaml --out "$data/bicycle_straight_lq.csv" >/dev/null
"$maker" trajectory "$out/paper002_fig6_trajectory" "$data/bicycle_turn_lq.csv"
"$maker" lean_response "$out/paper002_fig7_lean" "$data/bicycle_turn_lq.csv" "$data/bicycle_straight_lq.csv"
"$maker" steer_response "$out/paper002_fig8_steer" "$data/bicycle_turn_lq.csv" "$data/bicycle_straight_lq.csv"

# Issue 17: the fit's validation offline. The "true" pendulum (Jm +20 %, Kt -10 %, B > 0) under
# the nominal controller, sampled with noise; fitted from the nominal values (docs/fit.md).
"$rigflow" run tests/fit/data/tlip_fit_truth.yaml --set seed=3 --out "$data/fit_truth.csv" >/dev/null
"$rigflow" fit diagrams/tlip_momentum.yaml --data "$data/fit_truth.csv" --param plant.Jm --param plant.Kt \
  --param plant.B --input plant.V=drive.out --output plant.x=sample.out --hold zoh --segment 0.5 --max-step 0.005 \
  --compare "$data/fit_comparison.csv" >/dev/null
"$maker" fit "$out/issue17_fit_before_after" "$data/fit_comparison.csv"
