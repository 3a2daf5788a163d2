rigflow: 1
blocks:
  u: {type: constant, value: 1}
  error: {type: sum, signs: "+-"}
  k: {type: gain, k: 2}
wires:
  - u.out -> error.in0
  - error.out -> k.in
  - k.out -> error.in1
