# yaml-language-server: $schema=../docs/schema/diagram.schema.json
rigflow: 1
name: saturated_integrator
description: >
  An integrator held between -limit and +limit, driven by u = amplitude cos(omega t).
  Free, y = (amplitude/omega) sin(omega t): it reaches +limit at
  t1 = asin(limit omega / amplitude) / omega, stays there while u > 0 and leaves when u turns
  negative at t2 = pi / (2 omega). It then falls as y = limit + (amplitude/omega)(sin(omega t) - 1)
  and reaches -limit where sin(omega t) = 1 - 2 limit omega / amplitude, stays there until u turns
  positive at 3 pi / (2 omega), and so on with period 2 pi / omega. Reaching and leaving a limit
  are zero crossings, so CVODE locates each of these instants.
parameters:
  amplitude: 1
  frequency: 0.5 Hz    # omega = pi rad/s; the free swing (1/pi = 0.318) exceeds the limit
  limit: 0.25
blocks:
  # The sine source with a 90 degree phase is the cosine.
  drive: {type: sine, amplitude: amplitude, frequency: frequency, phase: 90 deg}
  y:     {type: integrator, x0: 0, lower: -limit, upper: limit}
wires:
  - drive.out -> y.in
log: [drive.out, y.out]
simulation:
  t_end: 4 s
  dt_out: 0.01 s
  solver: {method: bdf, rtol: 1e-9, atol: 1e-12}
