rigflow: 1
blocks:
  u: {type: constant, value: 1}
  k: {type: gain, kk: 2}
wires: [u.out -> k.in]
