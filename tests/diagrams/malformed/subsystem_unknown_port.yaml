rigflow: 1
blocks:
  u: {type: constant, value: 1}
  lag:
    type: subsystem
    ports: {inputs: [input], outputs: [output]}
    blocks:
      y: {type: integrator}
    wires:
      - input -> y.in
      - y.out -> output
wires:
  - u.out -> lag.inptu
