rigflow: 1
blocks:
  u: {type: constant, value: 1}
simulation:
  t_end: 1
  solver: {method: rk45}
