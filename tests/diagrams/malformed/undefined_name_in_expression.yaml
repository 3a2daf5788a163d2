rigflow: 1
parameters:
  tau: 0.5 s
blocks:
  u: {type: constant, value: 1}
  k: {type: gain, k: 1/tua}
wires: [u.out -> k.in]
