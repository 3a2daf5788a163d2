# yaml-language-server: $schema=../docs/schema/diagram.schema.json
rigflow: 1
name: first_order_lag
description: >
  Step response of a first-order lag tau*y' = u - y, built from a sum, a gain and an
  integrator. Analytic solution for t >= t_step: y = 1 - exp(-(t - t_step)/tau).
parameters:
  tau: 0.5 s
  t_step: 0.1 s
blocks:
  u:     {type: step, time: t_step, before: 0, after: 1}
  error: {type: sum, signs: "+-"}
  rate:  {type: gain, k: 1/tau}
  y:     {type: integrator, x0: 0}
wires:
  - u.out -> error.in0
  - y.out -> error.in1
  - error.out -> rate.in
  - rate.out -> y.in
log: [u.out, y.out]
simulation:
  t_end: 5 s
  dt_out: 0.01 s
  solver: {method: bdf, rtol: 1e-9, atol: 1e-12}
