rigflow: 2
blocks:
  u: {type: constant, value: 1}
