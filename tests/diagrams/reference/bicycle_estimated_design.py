#!/usr/bin/env python3
"""How diagrams/bicycle_estimated.yaml's process noise Qn was chosen (a design aid, not a test reference).

For each diagonal Qn of a grid it prints
  - the slowest estimator pole, max |eig(Ad - L C)|, from `rigflow analyze` on a copy of the
    diagram's filter alone (analyze does not load the hwio sensor blocks);
  - from `rigflow run` of the whole diagram with seeds 101-103 (not the tests' 1-5): the worst
    RMS of x_hat - x per state after 1 s, against the true state of the same run, the worst
    |mean lean - posture| over the last second, and the range of the bias estimate at 5 s.
Run from the repository root: python3 tests/diagrams/reference/bicycle_estimated_design.py [BUILD]
(BUILD defaults to build/). Only the standard library.
"""
import csv
import math
import os
import re
import subprocess
import sys
import tempfile

BUILD = sys.argv[1] if len(sys.argv) > 1 else "build"
RIGFLOW = os.path.join(BUILD, "rigflow")
DIAGRAM = "diagrams/bicycle_estimated.yaml"
LEAN_TURN = 0.5839217482
SEEDS = (101, 102, 103)

FILTER_ONLY = """rigflow: 1
name: bicycle_estimated_filter
blocks:
  bike: {{type: bicycle_whipple, speed: 6}}
  zero: {{type: constant, value: 0}}
  torques: {{type: constant, value: [0, 0]}}
  reading: {{type: constant, value: [0, 0]}}
  filter: {{type: kalman_filter, period: 1 ms, plant: bike, fix: {{turn_radius: 5 m, forward_speed: 6 m/s}},
           C: [[0, 1, 0, 0], [0, 0, 1, 0]], bias_on: [1], Qn: {qn},
           Rn: [(2*pi/16000)^2/12, 1e-6/12 + (2e-4)^2/1e-3]}}
wires: [zero.out -> bike.lean_torque, zero.out -> bike.steer_torque, zero.out -> bike.drive_torque,
        torques.out -> filter.u, reading.out -> filter.y]
"""


def slowest_pole(qn, directory):
    path = os.path.join(directory, "filter.yaml")
    with open(path, "w") as f:
        f.write(FILTER_ONLY.format(qn=qn))
    said = subprocess.run([RIGFLOW, "analyze", path], capture_output=True, text=True).stdout
    poles = re.search(r"\|poles\|: ([0-9. e+-]+)", said)
    return max(float(p) for p in poles.group(1).split()) if poles else float("nan")


def run_figures(qn, seed, directory):
    out = os.path.join(directory, "run.csv")
    subprocess.run([RIGFLOW, "run", DIAGRAM, "--set", "filter.Qn=" + qn, "--set", "seed=%d" % seed, "--out", out],
                   check=True, capture_output=True)
    rows = list(csv.DictReader(open(out)))
    t_end = float(rows[-1]["t"])
    squared, n, lean, m = [0.0] * 4, 0, 0.0, 0
    for row in rows:
        t = float(row["t"])
        if t >= 1.0:
            for j in range(4):
                squared[j] += (float(row["filter.x_hat[%d]" % j]) - float(row["bike.state[%d]" % j])) ** 2
            n += 1
        if t >= t_end - 1.0:
            lean += float(row["bike.state[0]"])
            m += 1
    return [math.sqrt(s / n) for s in squared], abs(lean / m - LEAN_TURN), float(rows[-1]["filter.x_hat[4]"])


def main():
    grid = [("1e-7", "1e-6", "1e-10")]  # a lean-rate row of the steer rate's size: the slow pole
    grid += [("1e-12", q3, qb) for q3 in ("1e-9", "1e-8", "1e-7") for qb in ("1e-10", "1e-9", "1e-8")]
    print("Qn = [1e-14, 1e-14, lean rate, steer rate, bias]; RMS of x_hat - x after 1 s, worst of seeds %s" % (SEEDS,))
    with tempfile.TemporaryDirectory(prefix="bike-design-") as directory:
        for q2, q3, qb in grid:
            qn = "[1e-14, 1e-14, %s, %s, %s]" % (q2, q3, qb)
            figures = [run_figures(qn, seed, directory) for seed in SEEDS]
            rms = [max(f[0][j] for f in figures) for j in range(4)]
            print("%-38s slowest pole %.6f  RMS lean %.2e steer %.2e lean rate %.2e steer rate %.2e  "
                  "|lean - posture| %.1e  bias %.4f..%.4f" %
                  (qn, slowest_pole(qn, directory), *rms, max(f[1] for f in figures), min(f[2] for f in figures),
                   max(f[2] for f in figures)), flush=True)


if __name__ == "__main__":
    main()
