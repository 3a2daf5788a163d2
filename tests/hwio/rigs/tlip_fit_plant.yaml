rigflow: 1
name: tlip_fit_plant
description: >
  The known truth of issue 17's validation: paper 000's pendulum with its rotor inertia 20 %
  above tlip's default (Jm 0.015 -> 0.018 kg m^2), its torque constant 10 % below (Kt 2.986 ->
  2.6874 N m/A) and a viscous joint friction that the diagram's default lacks (B 0.02 N m s),
  read by noisy sensors: 1e-6 rad/sqrt(Hz) on the angles (3.2e-5 rad per 1 ms sample) and
  5e-6 (rad/s)/sqrt(Hz) on the rates (1.6e-4 rad/s). `seed` picks the noise.
parameters:
  seed: 1
blocks:
  plant:
    type: tlip
    initial: [0.1370, -0.0015, -0.3517, 0.0]
    Jm: 0.018
    Kt: 2.6874
    B: 0.02
    tilt_stops: [-90 deg, 90 deg]
  theta1: {type: analog_input, scale: 1e-6, offset: -8.388608, bits: 24, period: 1 ms, noise_density: 1e-6, seed: seed}
  theta1_rate: {type: analog_input, scale: 1e-6, offset: -8.388608, bits: 24, period: 1 ms, noise_density: 5e-6, seed: seed + 100}
  theta2: {type: analog_input, scale: 1e-6, offset: -8.388608, bits: 24, period: 1 ms, noise_density: 1e-6, seed: seed + 200}
  theta2_rate: {type: analog_input, scale: 1e-6, offset: -8.388608, bits: 24, period: 1 ms, noise_density: 5e-6, seed: seed + 300}
  motor: {type: constant, value: 0}
wires:
  - motor.out -> plant.V
  - plant.x[0] -> theta1.in
  - plant.x[1] -> theta1_rate.in
  - plant.x[2] -> theta2.in
  - plant.x[3] -> theta2_rate.in
log: [plant.x, motor.out]
