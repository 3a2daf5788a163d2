rigflow: 1
blocks:
  input-signal: {type: constant, value: 1}
