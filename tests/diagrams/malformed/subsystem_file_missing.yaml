rigflow: 1
blocks:
  u: {type: constant, value: 1}
  arm: {type: subsystem, file: no_such_arm.yaml}
wires: [u.out -> arm.u]
