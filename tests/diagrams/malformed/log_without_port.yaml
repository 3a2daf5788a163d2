rigflow: 1
blocks:
  u: {type: constant, value: 1}
log: [u]
