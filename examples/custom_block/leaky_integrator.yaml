rigflow: 1
name: leaky_integrator_demo
description: >
  A block type defined by the example program (leaky_integrator, dx/dt = in - x/tau) driven by
  a step. Analytic answer, with u = before for t < t_step and after from then on:
  x(t) = tau*u + (x(t_k) - tau*u) * exp(-(t - t_k)/tau) on each piece (t_k its start).
parameters:
  tau: 0.5 s
blocks:
  u:   {type: step, time: 0.5 s, before: 0, after: 3}
  lag: {type: leaky_integrator, tau: tau, x0: 1}
wires:
  - u.out -> lag.in
log: [u.out, lag.out]
simulation:
  t_end: 4 s
  dt_out: 0.01 s
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
