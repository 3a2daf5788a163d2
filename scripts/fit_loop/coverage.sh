#!/usr/bin/env bash
# usage: coverage.sh BUILD_DIR FIRST_SEED LAST_SEED   (docs/fit.md, "In the loop")
# Runs scripts/fit_loop/run_seed.sh for every seed in FIRST..LAST, one after the other (about a
# minute each), and prints its lines, then per parameter the RMS of z = (estimate - truth) /
# standard error (1 for honest standard errors) and how many of the 3N estimates lie outside
# 1.96 standard errors (an honest 95 % interval misses about 5 %), and the mean of each run's
# d2 = z' C^-1 z (C the fit's correlation matrix: chi-squared with 3 degrees of freedom, mean 3,
# for honest standard errors and correlations; rig_fit_loop_test.cc asserts the sum of three).
# `uptime` before and after.
set -euo pipefail
here=$(dirname "$0")
uptime
for s in $(seq "$2" "$3"); do bash "$here/run_seed.sh" "$1" "$s"; done | tee /tmp/fit-loop-coverage.txt
uptime
awk '{for (i = 0; i < 3; ++i) {z = $(10 + i); q[i] += z * z; if (z > 1.96 || z < -1.96) ++out};
  d += $14; if ($14 > 7.815) ++far; ++n}
  END {printf "%d seeds: RMS of z: Jm %.2f, Kt %.2f, B %.2f; outside 1.96 se: %d of %d; mean d2 %.2f (3 for honest intervals), above 7.815 (chi-squared 3, 95 %%): %d of %d\n",
       n, sqrt(q[0] / n), sqrt(q[1] / n), sqrt(q[2] / n), out, 3 * n, d / n, far, n}' /tmp/fit-loop-coverage.txt
