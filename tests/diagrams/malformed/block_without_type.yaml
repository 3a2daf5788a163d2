rigflow: 1
blocks:
  u: {value: 1}
