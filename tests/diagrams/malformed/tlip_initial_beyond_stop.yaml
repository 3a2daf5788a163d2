rigflow: 1
name: tlip_initial_beyond_stop
blocks:
  plant: {type: tlip, joint_stops: [-0.5, 0.5], initial: [0.1, 0, 0.7, 0]}
  motor: {type: constant, value: 0}
wires: [motor.out -> plant.V]
