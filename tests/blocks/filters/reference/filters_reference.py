#!/usr/bin/env python3
"""Writes the reference responses that tests/blocks/filters/filters_test.cc compares the
low_pass, high_pass and notch blocks with, all computed by SciPy:
  - discrete filters: scipy.signal.butter(order, cutoff, btype, fs=1/T) (which prewarps and uses
    the bilinear transform), and for the notch the analog notch with its centre prewarped,
    discretised by scipy.signal.bilinear; each filtered over the same input by lfilter;
  - continuous filters: the step response of scipy.signal.butter(..., analog=True) and of the
    analog notch, by scipy.signal.step.

Run from the repository root with Debian's python3 (python3-scipy):
    /usr/bin/python3 tests/blocks/filters/reference/filters_reference.py
"""
import math
import os

import numpy as np
from scipy import signal

HERE = os.path.dirname(os.path.abspath(__file__))

k = np.arange(300)
u = np.sin(0.05 * k) + 0.5 * (k >= 20) + 0.3 * np.sin(1.1 * k)

discrete = []  # name, b, a, period
for name, order, cutoff, period, btype in [("low_pass_4_5Hz", 4, 5.0, 0.01, "low"),
                                           ("high_pass_3_12Hz", 3, 12.0, 0.005, "high")]:
    b, a = signal.butter(order, cutoff, btype=btype, fs=1.0 / period)
    discrete.append((name, b, a))
# Notch at 50 Hz, Q = 5, T = 1 ms: the centre prewarped, then the bilinear transform.
period = 0.001
w0 = 2.0 / period * math.tan(math.pi * 50.0 * period)
b, a = signal.bilinear([1.0, 0.0, w0 * w0], [1.0, w0 / 5.0, w0 * w0], fs=1.0 / period)
discrete.append(("notch_50Hz_Q5", b, a))

with open(os.path.join(HERE, "discrete_filters.csv"), "w") as f:
    f.write("# lfilter of each design over u (see filters_reference.py)\n")
    f.write("k,u," + ",".join(name for name, _, _ in discrete) + "\n")
    ys = [signal.lfilter(b, a, u) for _, b, a in discrete]
    for i in k:
        f.write(f"{i},{u[i]!r}," + ",".join(repr(float(y[i])) for y in ys) + "\n")

t = np.linspace(0.0, 2.0, 41)
continuous = []
for name, order, cutoff, btype in [("low_pass_3_2Hz", 3, 2.0, "low"), ("high_pass_2_1Hz", 2, 1.0, "high")]:
    b, a = signal.butter(order, 2.0 * math.pi * cutoff, btype=btype, analog=True)
    continuous.append((name, b, a))
w0 = 2.0 * math.pi * 3.0
continuous.append(("notch_3Hz_Q2", [1.0, 0.0, w0 * w0], [1.0, w0 / 2.0, w0 * w0]))

with open(os.path.join(HERE, "continuous_step_responses.csv"), "w") as f:
    f.write("# scipy.signal.step of each analog design (see filters_reference.py)\n")
    f.write("t," + ",".join(name for name, _, _ in continuous) + "\n")
    ys = [signal.step((b, a), T=t)[1] for _, b, a in continuous]
    for i in range(len(t)):
        f.write(f"{t[i]!r}," + ",".join(repr(float(y[i])) for y in ys) + "\n")
