#!/usr/bin/env python3
"""Reference gains for tests/diagrams/bicycle_scheduled_test.cc, computed without rigflow.

Paper 002's straight-running LQ regulator (bicycle_straight_lq.yaml: Q = diag(100, 100, 1, 1),
R = diag(0.001, 1), state [lean, steer, lean rate, steer rate], input [lean torque, steer
torque]) designed at 2, 3, ..., 8 m/s on the benchmark bicycle's linearised equations
    M q'' + v C1 q' + (g K0 + v^2 K2) q = f,  q = [lean, steer],  g = 9.81,
with the coefficient matrices Meijaard, Papadopoulos, Ruina and Schwab (2007, Proc. R. Soc. A
463:1955, eq. 5.4) publish (restated in /work/shared/notes/papers.md). So
    A = [[0, I], [-M^-1 (g K0 + v^2 K2), -v M^-1 C1]],  B = [[0], [M^-1]],
and K = R^-1 B^T P, P from scipy.linalg.solve_continuous_are. As a check of the matrices the
script finds the benchmark's self-stable range (weave and capsize speeds, about 4.29 and
6.02 m/s, the same paper) by bisection on the largest real part of eig(A).

Output bicycle_scheduled.csv: '#' comments, one header line, then one matrix per row (rows,
cols, entries row by row): [speeds], then per speed its K (2 x 4), then [weave, capsize], then
the worst |lean| in degrees (sampled every 10 ms as the diagrams log it) of the diagrams' run
simulated on the linear model (simulate() below): [scheduled, single gain at 5 m/s].

Run from the repository root with Debian's python3 (python3-scipy 1.10):
    /usr/bin/python3 tests/diagrams/reference/bicycle_scheduled_reference.py
"""
import os

import numpy as np
from scipy import integrate, linalg, optimize

HERE = os.path.dirname(os.path.abspath(__file__))
G = 9.81
M = np.array([[80.81722, 2.31941332208709], [2.31941332208709, 0.29784188199686]])
C1 = np.array([[0, 33.86641391492494], [-0.85035641456978, 1.68540397397560]])
K0 = np.array([[-80.95, -2.59951685249872], [-2.59951685249872, -0.80329488458618]])
K2 = np.array([[0, 76.59734589573222], [0, 2.65431523794604]])
SPEEDS = [2, 3, 4, 5, 6, 7, 8]
Q = np.diag([100.0, 100.0, 1.0, 1.0])
R = np.diag([0.001, 1.0])


def model(v):
    m_inv = np.linalg.inv(M)
    a = np.block([[np.zeros((2, 2)), np.eye(2)], [-m_inv @ (G * K0 + v ** 2 * K2), -v * m_inv @ C1]])
    b = np.vstack([np.zeros((2, 2)), m_inv])
    return a, b


def gain(v):
    a, b = model(v)
    k = np.linalg.solve(R, b.T @ linalg.solve_continuous_are(a, b, Q, R))
    assert np.linalg.eigvals(a - b @ k).real.max() < 0
    return k


# The run of bicycle_scheduled.yaml on the linear model, with the speed v(t) as a state of its own:
# upright straight running, the drive torque tau = 200 (v_ref - v) on the rear wheel accelerates
# the total mass and the wheels' inertias, (m_T + I_Ryy / r_R^2 + I_Fyy / r_F^2) v' = tau / r_R
# (benchmark parameters, papers.md), and the lean-steer equations take the current v. The
# propeller (blocks/actuators/propeller_thrust.h, its defaults) is modelled as it is there:
# w_c = sign(T_c) sqrt(|T_c| / k_T), tau_p w' = w_c - w, lean torque = arm k_T w |w|.
M_EFFECTIVE = 2 + 85 + 4 + 3 + 0.12 / 0.3 ** 2 + 0.28 / 0.35 ** 2
K_T, TAU_P, MAX_THRUST, ARM = 6.54e-5, 0.05, 30.0, 1.0
PUSH, PUSH_WIDTH, PUSH_TIMES = 20.0, 0.2, [0.5, 2.5, 4.5, 6.5]


def speed_reference(t):
    return min(max(3 + (t - 1), 3), 7) if t > 1 else 3.0


def push(t):
    return PUSH if any(t0 <= t < t0 + PUSH_WIDTH for t0 in PUSH_TIMES) else 0.0


def simulate(gain_of_speed):
    m_inv = np.linalg.inv(M)

    def rhs(t, s):
        q, dq, w, v = s[:2], s[2:4], s[4], s[5]
        u = -gain_of_speed(v) @ s[:4]
        thrust = np.clip(u[0] / ARM, -MAX_THRUST, MAX_THRUST)
        w_c = np.sign(thrust) * np.sqrt(abs(thrust) / K_T)
        f = np.array([ARM * K_T * w * abs(w) + push(t), u[1]])
        ddq = m_inv @ (f - v * C1 @ dq - (G * K0 + v ** 2 * K2) @ q)
        dv = 200 * (speed_reference(t) - v) / 0.3 / M_EFFECTIVE
        return np.concatenate([dq, ddq, [(w_c - w) / TAU_P, dv]])

    # Stepped through every place the inputs jump or kink, as the diagram's events do.
    edges = sorted({0.0, 1.0, 5.0, 8.0} | {t for t0 in PUSH_TIMES for t in (t0, t0 + PUSH_WIDTH)})
    state, lean, times = np.array([0, 0, 0, 0, 0, 3.0]), [], []
    grid = np.round(np.arange(0, 801) * 0.01, 10)
    for a, b in zip(edges[:-1], edges[1:]):
        inside = grid[(grid >= a) & (grid < b)] if b < 8 else grid[grid >= a]
        solution = integrate.solve_ivp(rhs, (a, b), state, method="LSODA", rtol=1e-10, atol=1e-12,
                                       t_eval=inside, max_step=1e-3)
        lean.extend(solution.y[0])
        times.extend(solution.t)
        state = solution.y[:, -1]
    return np.array(times), np.array(lean)


def schedule(gains):
    def gain(v):
        v = min(max(v, SPEEDS[0]), SPEEDS[-1])
        j = min(int(np.searchsorted(SPEEDS, v, side="right")) - 1, len(SPEEDS) - 2)
        w = (v - SPEEDS[j]) / (SPEEDS[j + 1] - SPEEDS[j])
        return (1 - w) * gains[j] + w * gains[j + 1]
    return gain


def growth(v):
    return np.linalg.eigvals(model(v)[0]).real.max()


def row(m):
    m = np.atleast_2d(np.asarray(m, dtype=float))
    return [m.shape[0], m.shape[1]] + [repr(float(v)) for v in m.reshape(-1)]


def main():
    weave = optimize.brentq(growth, 3.0, 5.0, xtol=1e-12)
    capsize = optimize.brentq(growth, 5.5, 6.5, xtol=1e-12)
    assert abs(weave - 4.29) < 0.01 and abs(capsize - 6.02) < 0.01, (weave, capsize)
    rows = [("speeds (m/s)", [SPEEDS])] + [("K at %g m/s" % v, gain(v)) for v in SPEEDS]
    rows.append(("weave and capsize speeds (m/s)", [[weave, capsize]]))
    gains = [gain(v) for v in SPEEDS]
    _, lean_scheduled = simulate(schedule(gains))
    _, lean_single = simulate(lambda v: gains[SPEEDS.index(5)])
    worst = [np.degrees(np.abs(lean_scheduled).max()), np.degrees(np.abs(lean_single).max())]
    rows.append(("worst |lean| (deg) on the linear model, every 10 ms: scheduled, single gain at 5 m/s", [worst]))
    with open(os.path.join(HERE, "bicycle_scheduled.csv"), "w") as out:
        out.write("# paper 002 bicycle: straight-running LQ gains on the benchmark's linear model "
                  "(see bicycle_scheduled_reference.py)\n")
        out.write("rows,cols,values\n")
        for label, m in rows:
            out.write("# " + label + "\n" + ",".join(str(v) for v in row(m)) + "\n")
    for v in SPEEDS:
        print("K(%g) =" % v, gain(v).reshape(-1))
    print("weave %.4f, capsize %.4f m/s" % (weave, capsize))
    print("worst |lean| on the linear model: scheduled %.4f deg, single gain (5 m/s) %.4f deg" % tuple(worst))


if __name__ == "__main__":
    main()
