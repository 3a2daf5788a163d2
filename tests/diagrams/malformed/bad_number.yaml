rigflow: 1
blocks:
  u: {type: constant, value: 1}
  k: {type: gain, k: 2..5}
wires: [u.out -> k.in]
