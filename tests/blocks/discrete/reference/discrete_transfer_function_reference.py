#!/usr/bin/env python3
"""Writes the reference outputs that tests/blocks/discrete/discrete_transfer_function_test.cc
compares the discrete_transfer_function block with: SciPy's lfilter (num/den) and sosfilt (a
4th-order Butterworth low-pass as second-order sections) on one input sequence.

Run from the repository root with Debian's python3 (python3-scipy):
    /usr/bin/python3 tests/blocks/discrete/reference/discrete_transfer_function_reference.py
"""
import math
import os

import numpy as np
from scipy import signal

HERE = os.path.dirname(os.path.abspath(__file__))

# The input: two sines and a step at sample 10, 200 samples.
k = np.arange(200)
u = np.sin(0.3 * k) + 0.5 * (k >= 10) + 0.1 * np.cos(1.7 * k)

# A second-order filter in z^-1 (poles of z^2 - 1.1 z + 0.5, radius sqrt(0.5)), a0 not 1 on purpose.
num = [0.4, 0.2, -0.1]
den = [2.0, -2.2, 1.0]
y_tf = signal.lfilter(num, den, u)

sos = signal.butter(4, 0.2, output="sos")  # cutoff 0.2 of Nyquist
y_sos = signal.sosfilt(sos, u)

with open(os.path.join(HERE, "discrete_transfer_function_sos.csv"), "w") as f:
    f.write("b0,b1,b2,a0,a1,a2\n")
    for row in sos:
        f.write(",".join(repr(float(v)) for v in row) + "\n")

with open(os.path.join(HERE, "discrete_transfer_function_reference.csv"), "w") as f:
    f.write("# scipy.signal.lfilter([0.4, 0.2, -0.1], [2.0, -2.2, 1.0], u) and sosfilt(butter(4, 0.2, 'sos'), u)\n")
    f.write("k,u,lfilter,sosfilt\n")
    for i in range(len(k)):
        f.write(f"{i},{u[i]!r},{y_tf[i]!r},{y_sos[i]!r}\n")
