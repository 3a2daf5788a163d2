rigflow: 1
blocks:
  lag:
    type: subsystem
    ports: {inputs: [input], outputs: [output]}
    blocks:
      y: {type: integrator}
    wires:
      - input -> y.in
      - y.out -> output
log: [lag/y.out]
