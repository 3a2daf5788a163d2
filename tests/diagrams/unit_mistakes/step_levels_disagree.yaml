rigflow: 1
blocks:
  u: {type: step, before: 0 V, after: 2 A}
  y: {type: integrator}
wires: [u.out -> y.in]
simulation: {t_end: 1 s}
