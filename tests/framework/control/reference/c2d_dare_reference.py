#!/usr/bin/env python3
"""Writes the reference data that tests/framework/control/c2d_test.cc, dare_test.cc,
tests/blocks/control/dlqr_test.cc and tests/cli/linearize_discrete_test.cc compare with, all
computed by SciPy (1.10):
  - c2d_<model>_<method>.csv: scipy.signal.cont2discrete with method 'zoh' and 'bilinear';
    'tustin_prewarp' is Tustin with 2/h replaced by w / tan(w h / 2). SciPy has no prewarp
    option, so it is done by hand here: the bilinear map s = (2/tau)(z - 1)/(z + 1) with
    tau = 2 tan(w h / 2) / w is cont2discrete's 'gbt' (alpha = 1/2) at the step tau. The script
    checks the property that defines the prewarp, H_d(exp(j w h)) = H_c(j w), before writing.
  - dare_<case>.csv: scipy.linalg.solve_discrete_are(A, B, Q, R, s=N) on a discretised model,
    and K = (R + B^T P B)^-1 (B^T P A + N^T).

File layout (read by the tests): '#' lines are comments, then one header line, then one row per
matrix: rows, cols, the entries row by row. c2d files: [h, w] (w = 0 without prewarp), A, B, C,
D, Ad, Bd, Cd, Dd. dare files: A, B, Q, R, N (0 x 0 when there is no cross term), P, K.

Run from the repository root with Debian's python3 (python3-scipy):
    /usr/bin/python3 tests/framework/control/reference/c2d_dare_reference.py
"""
import math
import os

import numpy as np
from scipy import linalg, signal

HERE = os.path.dirname(os.path.abspath(__file__))


def models():
    """name: (A, B, C, D, h, prewarp w)"""
    four_a = np.array([[-0.5, 1.2, 0.0, 0.3],
                       [-2.0, -0.4, 0.7, 0.0],
                       [0.1, 0.0, -1.5, 2.2],
                       [0.0, -0.6, -1.1, -0.2]])
    four_b = np.array([[1.0, 0.0], [0.2, 0.5], [0.0, 1.0], [-0.3, 0.4]])
    four_c = np.array([[1.0, 0.0, 0.5, 0.0], [0.0, 1.0, 0.0, -0.2]])
    four_d = np.array([[0.0, 0.1], [0.0, 0.0]])
    return {
        # ZOH in closed form: Ad = [[1, h], [0, 1]], Bd = [h^2/2, h].
        "double_integrator": (np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[0.0], [1.0]]),
                              np.array([[1.0, 0.0]]), np.array([[0.0]]), 0.1, 5.0),
        "four_state": (four_a, four_b, four_c, four_d, 0.05, 10.0),
        # Characteristic polynomial s^3 + 2 s^2 + s - 2: one real root near 0.52 (unstable).
        "unstable": (np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [2.0, -1.0, -2.0]]),
                     np.array([[0.0], [0.0], [1.0]]), np.array([[1.0, 0.0, 0.0]]), np.array([[0.0]]), 0.2, 3.0),
        # The plant of tests/cli/trim_linearize_test.cc (kLinear), for `rigflow linearize --discrete`.
        "cli_linear": (np.array([[-1.0, 2.0], [0.0, -4.0]]), np.array([[1.0], [3.0]]), np.eye(2),
                       np.array([[0.5], [0.0]]), 0.1, 0.0),
    }


def row(m):
    m = np.atleast_2d(np.asarray(m, dtype=float))
    return [m.shape[0], m.shape[1]] + [repr(float(v)) for v in m.reshape(-1)]


def write(name, comment, header, matrices):
    with open(os.path.join(HERE, name), "w") as f:
        f.write("# " + comment + " (see c2d_dare_reference.py)\n")
        f.write(header + "\n")
        for label, m in matrices:
            f.write("# " + label + "\n")
            f.write(",".join(str(v) for v in row(m)) + "\n")


def frequency_response(a, b, c, d, s):
    return c @ np.linalg.solve(s * np.eye(a.shape[0]) - a, b) + d


def discretise(a, b, c, d, h, method, w):
    if method == "zoh":
        return signal.cont2discrete((a, b, c, d), h, method="zoh")[:4]
    if method == "tustin":
        return signal.cont2discrete((a, b, c, d), h, method="bilinear")[:4]
    tau = 2.0 * math.tan(w * h / 2.0) / w
    ad, bd, cd, dd, _ = signal.cont2discrete((a, b, c, d), tau, method="gbt", alpha=0.5)
    hd = frequency_response(ad, bd, cd, dd, np.exp(1j * w * h))
    hc = frequency_response(a, b, c, d, 1j * w)
    assert np.allclose(hd, hc, rtol=1e-12, atol=1e-12), (hd, hc)
    return ad, bd, cd, dd


def dare_case(name, a, b, q, r, n=None):
    p = linalg.solve_discrete_are(a, b, q, r, s=n)
    cross = np.zeros((a.shape[0], b.shape[1])) if n is None else n
    k = np.linalg.solve(r + b.T @ p @ b, b.T @ p @ a + cross.T)
    # The DARE residual, in the form with the cross term.
    g = b.T @ p @ a + cross.T
    residual = a.T @ p @ a - p - g.T @ np.linalg.solve(r + b.T @ p @ b, g) + q
    assert np.abs(residual).max() < 1e-9 * max(1.0, np.abs(p).max()), residual
    assert np.abs(np.linalg.eigvals(a - b @ k)).max() < 1.0
    write("dare_" + name + ".csv", "scipy.linalg.solve_discrete_are" + ("" if n is None else " with s = N"),
          "rows,cols,values", [("A", a), ("B", b), ("Q", q), ("R", r),
                               ("N", np.zeros((0, 0)) if n is None else n), ("P", p), ("K", k)])


def main():
    zoh = {}
    for name, (a, b, c, d, h, w) in models().items():
        methods = ["zoh", "tustin"] + (["tustin_prewarp"] if w > 0 else [])
        for method in methods:
            ad, bd, cd, dd = discretise(a, b, c, d, h, method, w)
            if method == "zoh":
                zoh[name] = (ad, bd)
            write("c2d_%s_%s.csv" % (name, method), "scipy.signal.cont2discrete, " + method, "rows,cols,values",
                  [("h, w", [[h, w if method == "tustin_prewarp" else 0.0]]), ("A", a), ("B", b), ("C", c),
                   ("D", d), ("Ad", ad), ("Bd", bd), ("Cd", cd), ("Dd", dd)])

    ad, bd = zoh["double_integrator"]
    dare_case("double_integrator_zoh", ad, bd, np.diag([1.0, 0.5]), np.array([[0.2]]))
    ad, bd = zoh["four_state"]
    q4 = np.diag([2.0, 1.0, 0.5, 3.0])
    r4 = np.array([[1.0, 0.2], [0.2, 0.5]])
    dare_case("four_state_zoh", ad, bd, q4, r4)
    n4 = np.array([[0.1, 0.0], [0.0, 0.05], [0.2, -0.1], [0.0, 0.1]])
    dare_case("four_state_zoh_cross", ad, bd, q4, r4, n4)
    ad, bd = zoh["unstable"]
    dare_case("unstable_zoh_cross", ad, bd, np.eye(3), np.array([[0.5]]), np.array([[0.1], [0.0], [0.05]]))


if __name__ == "__main__":
    main()
