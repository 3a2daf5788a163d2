name: no_version
blocks:
  u: {type: constant, value: 1}
