rigflow: 1
blocks:
  u: {type: step, time: 2 V}
  y: {type: integrator}
wires: [u.out -> y.in]
simulation: {t_end: 1 s}
