rigflow: 1
blocks:
  u: {type: constant, value: 1}
  arm: {type: subsystem, file: parts/recursive_arm.yaml}
wires: [u.out -> arm.u]
