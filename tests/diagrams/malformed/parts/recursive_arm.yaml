# A subsystem file that instantiates itself: expanding it would never end.
rigflow: 1
ports: {inputs: [u], outputs: [y]}
blocks:
  inner: {type: subsystem, file: recursive_arm.yaml}
wires:
  - u -> inner.u
  - inner.y -> y
