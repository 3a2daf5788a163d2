rigflow: 1
blocks:
  u: {type: constant, value: 1}
  u: {type: constant, value: 2}
