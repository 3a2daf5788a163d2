rigflow: 1
blocks:
  u: {type: constant, value: 1}
  k: {type: gain}
wires: [u.out -> k.in]
