# yaml-language-server: $schema=../../docs/schema/diagram.schema.json
rigflow: 1
name: tlip_rig_plant
description: >
  The plant behind the rig emulator for tlip_udp.yaml: the pendulum of paper 000 (equation 1)
  from the first row of Table 2. The constant feeding plant.V stands for the motor command; the
  emulator replaces it with the commands that arrive from the host.
blocks:
  plant:
    type: tlip
    initial: [0.1370, -0.0015, -0.3517, 0.0]
    # The floor (docs/rig.md, "The emulated rig at its edges"): the lower link lying flat. A
    # fallen pendulum lies there instead of turning through the ground.
    tilt_stops: [-90 deg, 90 deg]
  motor: {type: constant, value: 0}
wires:
  - motor.out -> plant.V
log: [plant.x, motor.out]
