rigflow: 1
blocks:
  lag:
    type: subsystem
    blocks:
      y: {type: integrator}
