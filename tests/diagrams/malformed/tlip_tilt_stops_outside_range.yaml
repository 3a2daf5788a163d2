rigflow: 1
name: tlip_tilt_stops_outside_range
blocks:
  plant: {type: tlip, tilt_stops: [-100 deg, 60 deg]}
  motor: {type: constant, value: 0}
wires: [motor.out -> plant.V]
