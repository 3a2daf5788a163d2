rigflow: 1
parameters:
  tau: 0.5 s
  theta: 10 deg
  late: tau + theta
blocks:
  u: {type: step, time: late}
  y: {type: integrator}
wires: [u.out -> y.in]
simulation: {t_end: 1 s}
