rigflow: 1
blocks:
  u: {type: constant, value: 1}
simulation:
  solver: {method: bdf, rtol: -1e-6}
