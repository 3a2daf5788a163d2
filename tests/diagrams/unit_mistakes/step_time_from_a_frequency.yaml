rigflow: 1
parameters:
  tau: 0.5 s
blocks:
  u: {type: step, time: 1/tau}
  y: {type: integrator}
wires: [u.out -> y.in]
simulation: {t_end: 1 s}
