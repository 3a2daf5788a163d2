#!/usr/bin/python3
"""The pendulum of diagrams/tlip_momentum.yaml in SciPy's solve_ivp (method BDF, Python
right-hand side): what a Python block-diagram tool pays at best for the same model.

Usage: /usr/bin/python3 bench/tlip_scipy.py PROBLEM.json
PROBLEM.json is written by `tlip_bench --problem_json=PATH` in the same run: parameters, LQR
gain, initial state, tolerances, and the hand-written C++ program's final state and rigflow's
median wall time. The equations are equation (1) of paper 000 with the errata, written here
again; the gyro's saturation switches mode at terminal events (solve_ivp restarts there, as
CVODE is re-initialised), steps are bounded by the output interval as in the C++ programs.

Prints the wall and CPU times (medians of 3), the step count, the largest difference of the final state
from the hand-written program's, and the ratios of these times to rigflow's.
"""
import json
import math
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp


def make_loop(p):
    h1, h2 = p["l1"] / 2, p["l2"] / 2
    M1 = (p["m1"] * h1 * h1 + p["J1"] + (p["m2"] + p["m3"] + p["m4"]) * p["l1"] ** 2 + p["J2"]) / 2
    M2 = (p["m3"] * h2 * h2 + p["J3"] + p["m4"] * p["l2"] ** 2 + p["J4"]) / 2
    M3 = p["l1"] * p["l2"] * (p["m3"] / 2 + p["m4"])
    M4 = -p["g"] * p["l1"] * (p["m1"] / 2 + p["m2"] + p["m3"] + p["m4"])
    M5 = -p["g"] * p["l2"] * (p["m3"] / 2 + p["m4"])
    per_volt, damping = p["Kt"] / p["R"], p["B"] + p["Kt"] * p["Kb"] / p["R"]
    th2_eq = p["theta2_trim"]
    th1_eq = math.atan(-M5 * math.sin(th2_eq) / (M4 + M5 * math.cos(th2_eq)))
    V0 = M5 * math.sin(th1_eq + th2_eq) / per_volt
    x_eq, K, limit, Jm = (th1_eq, 0.0, th2_eq, 0.0), p["K"], p["gyro_range"], p["Jm"]

    def rhs(_t, x, mode):
        th1, w1, th2, w2 = x
        measured = (th1, -limit if mode < 0 else limit if mode > 0 else w1, th2, w2)
        V = V0 - sum(K[j] * (measured[j] - x_eq[j]) for j in range(4))
        c2, s2, top = math.cos(th2), math.sin(th2), math.sin(th1 + th2)
        a, b, d = 2 * (M1 + M2) + 2 * M3 * c2, 2 * M2 + M3 * c2, 2 * M2 + Jm
        f1 = M3 * s2 * w2 * (2 * w1 + w2) - M4 * math.sin(th1) - M5 * top
        f2 = per_volt * V - M3 * s2 * w1 * w1 - damping * w2 - M5 * top
        det = a * d - b * b
        return [w1, (d * f1 - b * f2) / det, w2, (a * f2 - b * f1) / det]

    return rhs, limit


def settle(rate, limit, mode):
    if rate < -limit:
        return -1
    if rate > limit:
        return 1
    if -limit < rate < limit:
        return 0
    return mode


def simulate(p):
    """Final state, steps and events. No t_eval: solve_ivp keeps every step (so the steps can be
    counted) and interpolates nothing, which is its cheapest mode."""
    rhs, limit = make_loop(p)
    lower = lambda _t, x, _m: x[1] + limit
    upper = lambda _t, x, _m: x[1] - limit
    for edge in (lower, upper):
        edge.terminal = True
    t_end, dt = p["t_end"], p["dt_out"]
    t, x = 0.0, np.array(p["x0"], dtype=float)
    mode, steps, events = settle(x[1], limit, 0), 0, 0
    while t < t_end - 1e-12:
        sol = solve_ivp(rhs, (t, t_end), x, method="BDF", rtol=p["rtol"], atol=p["atol"], max_step=dt,
                        events=(lower, upper), args=(mode,))
        if sol.status < 0:
            raise RuntimeError(sol.message)
        steps += len(sol.t) - 1
        x = sol.y[:, -1]
        t = sol.t[-1]
        if sol.status == 1:  # an edge: switch the gyro's mode as the diagram does, restart there
            index = 0 if len(sol.t_events[0]) else 1
            t, x = sol.t_events[index][0], sol.y_events[index][0]
            direction = 1 if rhs(t, x, mode)[1] > 0 else -1
            mode = (-1 if direction < 0 else 0) if index == 0 else (1 if direction > 0 else 0)
            mode = settle(x[1], limit, mode)
            events += 1
    return x, steps, events


def main():
    p = json.load(open(sys.argv[1]))
    walls, cpus = [], []
    for _ in range(3):
        start, cpu_start = time.perf_counter(), time.process_time()
        final, steps, events = simulate(p)
        walls.append(time.perf_counter() - start)
        cpus.append(time.process_time() - cpu_start)
    wall, cpu = sorted(walls)[1], sorted(cpus)[1]
    difference = max(abs(a - b) for a, b in zip(final, p["handwritten_final"]))
    print(f"scipy solve_ivp BDF: wall time (median of 3) {wall * 1e3:.1f} ms, cpu {cpu * 1e3:.1f} ms, steps {steps} "
          f"(hand-written C++ {p['handwritten_steps']}), events {events}")
    print(f"scipy final state difference from the hand-written C++ program: {difference:.2e}")
    print(f"ratio scipy/rigflow: {wall / p['rigflow_wall_s']:.1f} wall, {cpu / p['rigflow_cpu_s']:.1f} cpu")
    return 0 if difference < 1e-5 else 1


if __name__ == "__main__":
    sys.exit(main())
