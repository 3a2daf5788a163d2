rigflow: 1
parameters:
  T: 90 deg
blocks:
  u: {type: step}
  y: {type: integrator}
wires: [u.out -> y.in]
simulation: {t_end: 2*T}
