#!/usr/bin/env python3
# How often would a bound on one HIL run's estimates fail, for the calibration measured in the
# loop? (docs/fit.md, "What the HIL test asserts"; tests/hwio/rig_fit_loop_test.cc.)
# Monte Carlo over runs of three seeds, each with errors z (in reported standard errors) of
# Jm, Kt, B drawn normal with the given means and spreads and Kt-B correlated as the fit reports
# (0.44; Jm's correlations, about 0.1, taken as 0). Prints, per calibration, the fraction of
# runs in which: three or more of the nine z lie outside 1.96; the summed d^2 = z' C^-1 z
# exceeds 27.877 (chi-squared 9's 99.9 % quantile); some |z| exceeds 5.
#   python3 scripts/fit_loop/assertion_rates.py [RUNS]
import math
import random
import sys

RHO = 0.44
CALIBRATIONS = {  # name: (spread of z for Jm, Kt, B), (mean of z)
    "honest": ((1.0, 1.0, 1.0), (0.0, 0.0, 0.0)),
    "72 HIL runs (RMS 1.25, 1.02, 0.93)": ((1.25, 1.0, 0.93), (0.33, -0.15, 0.24)),
    "20 HIL runs, 08:35 (RMS 1.26, 1.17, 1.11)": ((1.26, 1.17, 1.11), (0.3, -0.15, 0.2)),
}


def one_run(spread, mean, rng):
    outside, d2_sum, beyond_5 = 0, 0.0, False
    for _ in range(3):
        a, b, c = rng.gauss(0, 1), rng.gauss(0, 1), rng.gauss(0, 1)
        z = (mean[0] + spread[0] * a, mean[1] + spread[1] * b,
             mean[2] + spread[2] * (RHO * b + math.sqrt(1 - RHO * RHO) * c))
        outside += sum(abs(v) > 1.96 for v in z)
        beyond_5 = beyond_5 or any(abs(v) > 5 for v in z)
        d2_sum += z[0] ** 2 + (z[1] ** 2 - 2 * RHO * z[1] * z[2] + z[2] ** 2) / (1 - RHO * RHO)
    return outside >= 3, d2_sum > 27.877, beyond_5


def main():
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 200000
    rng = random.Random(1)
    for name, (spread, mean) in CALIBRATIONS.items():
        counts = [0, 0, 0]
        for _ in range(runs):
            for i, failed in enumerate(one_run(spread, mean, rng)):
                counts[i] += failed
        print("%s: 3+ of 9 outside %.4f, summed d2 > 27.877 %.4f, some |z| > 5 %.6f"
              % (name, counts[0] / runs, counts[1] / runs, counts[2] / runs))


if __name__ == "__main__":
    main()
