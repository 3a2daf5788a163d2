#!/usr/bin/env python3
"""How diagrams/tlip_estimated.yaml's process noise Qn was chosen (a design aid, not a test reference).

The linear loop of that diagram, without rigflow: the pendulum's 1 ms ZOH model and dlqr gain
Kd from tests/diagrams/reference/tlip_discrete_lqr.csv (its own numpy model), the sensors'
one sample of delay (y[k] = C x[k-1], which the filter does not model), and the steady-state
Kalman filter on the bias-augmented model with Rn from the sensor models. For a grid of
diagonal Qn it prints the largest |eigenvalue| of the whole loop; the diagram uses the best,
whose slowest pole, 0.99876, is the LQR's own (exp(-1.2 h)). Qn's the sensor models suggest
(plant rows 1e-14 .. 5e-8, bias drift^2 h = 1e-11) give a stable but slower loop, and some
larger plant rows make the delayed loop unstable.
Run from the repository root: /usr/bin/python3 tests/diagrams/reference/tlip_estimated_design.py
"""
import itertools
import math
import os
import sys

import numpy as np
from scipy import linalg, signal

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "blocks", "control", "reference"))
from kalman_bias_reference import read_rows  # noqa: E402

H = 1e-3


def loop_magnitude(ad, bd, c5, kd, qn, rn):
    p = linalg.solve_discrete_are(ad.T, c5.T, qn, rn)
    s = c5 @ p @ c5.T + rn
    gain_l, gain_m = ad @ p @ c5.T @ np.linalg.inv(s), p @ c5.T @ np.linalg.inv(s)
    n = 4 + 5 + 2  # plant, filter prediction, delayed measurement
    y = np.zeros((2, n)); y[:, 9:11] = np.eye(2)
    xp = np.zeros((5, n)); xp[:, 4:9] = np.eye(5)
    x = np.zeros((4, n)); x[:, 0:4] = np.eye(4)
    u = -kd @ (xp + gain_m @ (y - c5 @ xp))[:4]
    t = np.zeros((n, n))
    t[0:4] = ad[:4, :4] @ x + bd[:4] @ u
    t[4:9] = ad @ xp + bd @ u + gain_l @ (y - c5 @ xp)
    t[9:11] = c5[:, :4] @ x
    return np.abs(np.linalg.eigvals(t)).max()


def main():
    rows = read_rows(os.path.join(HERE, "tlip_discrete_lqr.csv"))
    a, b, kd = rows[1], rows[2], rows[6]
    a5 = np.zeros((5, 5)); a5[:4, :4] = a
    b5 = np.vstack([b, [[0.0]]])
    c5 = np.array([[0, 0, 1, 0, 0], [0, 1, 0, 0, 1]], dtype=float)
    ad, bd, _, _, _ = signal.cont2discrete((a5, b5, c5, np.zeros((2, 1))), H, method="zoh")
    q = 2 * math.pi / (2000 * 111)
    rn = np.diag([q * q / 12, 1e-3 ** 2 / 12 + 2e-4 ** 2 / H])
    results = []
    for qn in itertools.product([1e-14, 1e-11, 1e-9], [1e-10, 1e-8, 1e-7], [1e-14, 1e-10], [1e-8, 5e-8, 1e-6, 1e-4],
                                [1e-11, 1e-9, 1e-7]):
        results.append((loop_magnitude(ad, bd, c5, kd, np.diag(qn), rn), qn))
    results.sort()
    for magnitude, qn in results[:5]:
        print("max |eig| %.6f  Qn = %s" % (magnitude, list(qn)))
    print("the sensor-model Qn [1e-14, 1e-8, 1e-14, 5e-8, 1e-11]: max |eig| %.6f"
          % loop_magnitude(ad, bd, c5, kd, np.diag([1e-14, 1e-8, 1e-14, 5e-8, 1e-11]), rn))


if __name__ == "__main__":
    main()
