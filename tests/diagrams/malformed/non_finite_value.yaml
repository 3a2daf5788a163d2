rigflow: 1
parameters:
  zero: 0
blocks:
  u: {type: constant, value: 1}
  k: {type: gain, k: 1/zero}
wires: [u.out -> k.in]
