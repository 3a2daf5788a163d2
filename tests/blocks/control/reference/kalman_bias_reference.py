#!/usr/bin/env python3
"""Reference for kalman_filter's `bias_on` (tests/blocks/control/kalman_bias_test.cc), without rigflow.

The pendulum of paper 000 linearised at its trim (theta2 = -20 deg) by
tests/diagrams/reference/tlip_discrete_lqr_reference.py (its own numpy model; rows A and B of
tlip_discrete_lqr.csv), measured by y = [theta2, theta1' + b] with b a constant gyro bias: the
augmented continuous pair
    A5 = [[A, 0], [0, 0]],  B5 = [B; 0],  C5 = [[0, 0, 1, 0, 0], [0, 1, 0, 0, 1]],
discretised by zero-order hold at h = 1 ms (scipy.signal.cont2discrete), and the steady-state
filter: P from scipy.linalg.solve_discrete_are on the dual pair (Ad^T, C5^T, Qn, Rn),
L = Ad P C^T (C P C^T + Rn)^-1 (the prediction gain) and M = P C^T (C P C^T + Rn)^-1.
Qn and Rn are diagrams/tlip_estimated.yaml's.

Output kalman_bias.csv: '#' comments, a header, then one matrix per row (rows, cols, entries):
Qn, Rn, Ad, Bd, C, L, M, |eig(Ad - L C)|.
Run from the repository root: /usr/bin/python3 tests/blocks/control/reference/kalman_bias_reference.py
"""
import math
import os

import numpy as np
from scipy import linalg, signal

HERE = os.path.dirname(os.path.abspath(__file__))
LQR_CSV = os.path.join(HERE, "..", "..", "..", "diagrams", "reference", "tlip_discrete_lqr.csv")
H = 1e-3


def read_rows(path):
    rows = []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or line.startswith("rows"):
                continue
            v = [float(s) for s in line.split(",")]
            rows.append(np.array(v[2:]).reshape(int(v[0]), int(v[1])))
    return rows


def row(m):
    m = np.atleast_2d(np.asarray(m, dtype=float))
    return [m.shape[0], m.shape[1]] + [repr(float(v)) for v in m.reshape(-1)]


def main():
    rows = read_rows(LQR_CSV)
    a, b = rows[1], rows[2]
    a5 = np.zeros((5, 5))
    a5[:4, :4] = a
    b5 = np.vstack([b, [[0.0]]])
    c5 = np.array([[0, 0, 1, 0, 0], [0, 1, 0, 0, 1]], dtype=float)
    ad, bd, _, _, _ = signal.cont2discrete((a5, b5, c5, np.zeros((2, 1))), H, method="zoh")
    q_enc = 2 * math.pi / (2000 * 111)
    qn = np.diag([1e-14, 1e-8, 1e-10, 1e-8, 1e-9])
    rn = np.diag([q_enc ** 2 / 12, 1e-3 ** 2 / 12 + 2e-4 ** 2 / H])
    p = linalg.solve_discrete_are(ad.T, c5.T, qn, rn)
    s = c5 @ p @ c5.T + rn
    l = ad @ p @ c5.T @ np.linalg.inv(s)
    m = p @ c5.T @ np.linalg.inv(s)
    magnitudes = np.abs(np.linalg.eigvals(ad - l @ c5))
    assert magnitudes.max() < 1, magnitudes
    out_rows = [("Qn", qn), ("Rn", rn), ("Ad", ad), ("Bd", bd), ("C", c5), ("L", l), ("M", m),
                ("|eig(Ad - L C)|", [np.sort(magnitudes)])]
    with open(os.path.join(HERE, "kalman_bias.csv"), "w") as out:
        out.write("# paper 000 TLIP with a gyro-bias state, 1 kHz Kalman filter (see kalman_bias_reference.py)\n")
        out.write("rows,cols,values\n")
        for label, mat in out_rows:
            out.write("# " + label + "\n" + ",".join(str(v) for v in row(mat)) + "\n")
    print("|eig(Ad - L C)| =", np.sort(magnitudes))


if __name__ == "__main__":
    main()
