#!/usr/bin/env python3
"""Poles, zeros, loop margins and Bode points of the DC motor servo of issue 19, without rigflow,
for tests/cli/loop_report_test.cc.

The diagrams: examples/servo/dc_motor_servo.yaml (stable gains) and
tests/diagrams/dc_motor_servo_unstable.yaml (the issue's unstable gains). From their numbers:
  motor   P(s) = theta / V = K / (s ((J s + b)(L s + R) + K^2))
  PID     V = Kp e + Ki / s e - Kd s / (tau s + 1) theta,  e = r - theta,  tau = 1 / N
  closed loop r -> theta, built here as a 5-state model: the motor's [theta, omega, i], the
  integral of e, and the derivative filter's state xf (tau xf' = theta - xf, its output
  (theta - xf) / tau). Its poles are numpy.linalg.eigvals of that A; its zeros
  scipy.signal.ss2zpk (analytically -Ki/Kp and -N: the derivative acts on theta only).
  loop opened at the drive (the saturation's output, its slope 1 inside the limits):
          L(s) = P(s) (Kp + Ki / s + Kd s / (tau s + 1)),
  evaluated by scipy.signal.freqresp; crossings by scipy.optimize.brentq on |L| - 1 and Im L;
  Ms and the disk margin 2 / max |(1 - L)/(1 + L)| by minimize_scalar around the grid maximum.
Writes dc_motor_servo.csv: '#' comments, a header 'quantity,case,values...' and one row each.

Run from the repository root with Debian's python3 (python3-scipy 1.10):
    /usr/bin/python3 tests/diagrams/reference/dc_motor_servo_reference.py
"""
import os
import warnings

import numpy as np
from scipy import signal
from scipy.optimize import brentq, minimize_scalar

HERE = os.path.dirname(os.path.abspath(__file__))
J, B_VISCOUS, K, R, L = 0.01, 0.1, 0.05, 1.0, 0.01
N = 100.0
GAINS = {"stable": (6.0, 2.0, 0.6), "unstable": (4.0, 40.0, 0.05)}


def closed_loop(kp, ki, kd):
    a = np.zeros((5, 5))
    a[0, 1] = 1
    a[1, 1], a[1, 2] = -B_VISCOUS / J, K / J
    a[2, 1], a[2, 2] = -K / L, -R / L
    # V = kp (r - theta) + ki z - kd N (theta - xf), entering i' through 1/L
    a[2, 0] += (-kp - kd * N) / L
    a[2, 3] += ki / L
    a[2, 4] += kd * N / L
    a[3, 0] = -1          # z' = r - theta
    a[4, 0], a[4, 4] = N, -N  # xf' = (theta - xf) / tau
    b = np.zeros((5, 1))
    b[2, 0], b[3, 0] = kp / L, 1
    c = np.zeros((1, 5))
    c[0, 0] = 1
    return a, b, c, np.zeros((1, 1))


def loop(kp, ki, kd):
    p_num = np.array([K])
    p_den = np.polymul([1.0, 0.0], np.polyadd(np.polymul([J, B_VISCOUS], [L, R]), [K * K]))
    # Kp + Ki/s + Kd s/(tau s + 1) = (Kp s (tau s + 1) + Ki (tau s + 1) + Kd s^2) / (s (tau s + 1))
    tau = 1 / N
    c_num = np.polyadd(np.polyadd(kp * np.array([tau, 1.0, 0.0]), ki * np.array([tau, 1.0])), kd * np.array([1.0, 0.0, 0.0]))
    c_den = np.array([tau, 1.0, 0.0])
    return signal.lti(np.polymul(c_num, p_num), np.polymul(c_den, p_den))


def sorted_complex(values):
    return sorted(values, key=lambda z: (abs(z), -z.imag))


rows = []
warnings.filterwarnings("ignore", category=signal.BadCoefficients)  # the ss2tf rounding above
for case, gains in GAINS.items():
    a, b, c, d = closed_loop(*gains)
    poles = sorted_complex(np.linalg.eigvals(a))
    zeros, _, _ = signal.ss2zpk(a, b, c, d)
    # ss2zpk goes through ss2tf, whose numerator keeps rounding-level leading coefficients: they
    # show as a pair of "zeros" near 1e8. The finite zeros are below 1e6; they must be -Ki/Kp, -N.
    zeros = sorted_complex([z for z in zeros if abs(z) < 1e6])
    kp, ki, _ = gains
    assert np.allclose(zeros, [-ki / kp, -N], rtol=1e-9), zeros
    rows.append(("poles_real", case, [z.real for z in poles]))
    rows.append(("poles_imag", case, [z.imag for z in poles]))
    rows.append(("zeros_real", case, [z.real for z in zeros]))
    rows.append(("zeros_imag", case, [z.imag for z in zeros]))
    print(case, "poles", np.round(poles, 4), "zeros", np.round(zeros, 4))

lti = loop(*GAINS["stable"])


def L_at(w):
    return signal.freqresp(lti, w=np.atleast_1d(w))[1]


w = np.logspace(-4, 6, 200001)
Lw = L_at(w)
gain_crossovers = [brentq(lambda x: abs(L_at(x)[0]) - 1, w[i], w[i + 1], xtol=1e-14, rtol=1e-15)
                   for i in np.nonzero(np.diff(np.sign(np.abs(Lw) - 1)))[0]]
phase_crossovers = [brentq(lambda x: L_at(x)[0].imag, w[i], w[i + 1], xtol=1e-14, rtol=1e-15)
                    for i in np.nonzero(np.diff(np.sign(Lw.imag)))[0] if Lw.real[i] < 0]
assert len(gain_crossovers) == 1, gain_crossovers
wc = gain_crossovers[0]
pm = np.degrees(np.angle(-L_at(wc)[0]))
if phase_crossovers:
    gms = [1 / abs(L_at(x)[0]) for x in phase_crossovers]
    best = int(np.argmin(np.abs(np.log(gms))))
    gm, wp = gms[best], phase_crossovers[best]
else:
    gm, wp = np.inf, np.nan
s_values = 1 / np.abs(1 + Lw)
i = int(np.argmax(s_values))
res = minimize_scalar(lambda lx: -1 / abs(1 + L_at(np.exp(lx))[0]), bounds=(np.log(w[i - 1]), np.log(w[i + 1])),
                      method="bounded", options={"xatol": 1e-12})
ms = max(s_values[i], -res.fun)
rows.append(("margins", "stable", [gm, wp, pm, wc, np.radians(pm) / wc, ms]))
# The disk margin (Seiler, Packard & Gahinet 2020, sigma = 0): alpha = 2 / max |(1 - L) / (1 + L)|.
d_values = np.abs((1 - Lw) / (1 + Lw))
i = int(np.argmax(d_values))
res = minimize_scalar(lambda lx: -abs((1 - L_at(np.exp(lx))[0]) / (1 + L_at(np.exp(lx))[0])),
                      bounds=(np.log(w[i - 1]), np.log(w[i + 1])), method="bounded", options={"xatol": 1e-12})
d_peak = max(d_values[i], -res.fun)
rows.append(("disk", "stable", [2 / d_peak, np.exp(res.x)]))
print("disk margin %.6g at %.6g rad/s" % (2 / d_peak, np.exp(res.x)))
print("GM %.6g at %.6g rad/s, PM %.6g deg at %.6g rad/s, Ms %.6g" % (gm, wp, pm, wc, ms))

# Bode points of L: magnitude (dB) and phase (degrees, unwrapped from the integrator's -90 at low w).
bode_w = np.logspace(-2, 4, 25)
bode_L = L_at(bode_w)
rows.append(("bode_w", "stable", list(bode_w)))
rows.append(("bode_db", "stable", list(20 * np.log10(np.abs(bode_L)))))
rows.append(("bode_phase_deg", "stable", list(np.degrees(np.unwrap(np.angle(bode_L))))))

with open(os.path.join(HERE, "dc_motor_servo.csv"), "w") as out:
    out.write("# written by dc_motor_servo_reference.py (numpy eigvals, scipy.signal.ss2zpk, freqresp, brentq); do not edit\n")
    out.write("# margins: gain_margin, phase_crossover, phase_margin_deg, gain_crossover, delay_margin, Ms; disk: alpha, frequency\n")
    out.write("quantity,case,values\n")
    for quantity, case, values in rows:
        out.write(quantity + "," + case + "," + ",".join("%.17g" % v for v in values) + "\n")
