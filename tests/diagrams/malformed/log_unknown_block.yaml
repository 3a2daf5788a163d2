rigflow: 1
blocks:
  signal: {type: constant, value: 1}
log: [signl.out]
