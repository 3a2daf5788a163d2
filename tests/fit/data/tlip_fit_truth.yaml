# yaml-language-server: $schema=../../../docs/schema/diagram.schema.json
rigflow: 1
name: tlip_fit_truth
description: >
  The data of the offline pendulum fit (docs/fit.md, issue 17 part 3's offline half): the "true"
  plant differs from the nominal tlip (Jm +20 %, Kt -10 %, B > 0); the nominal controller of
  tlip_momentum (the LQR designed from the nominal plant `nominal`) balances it from sampled,
  noisy measurements at 100 Hz, its command held over each period, with a small square-wave
  excitation added. Logged: the held voltage, the noisy measurements, the true state.
parameters:
  seed: 1
blocks:
  plant:
    type: tlip
    Jm: 0.018      # 1.2 * 0.015
    Kt: 2.6874     # 0.9 * 2.986
    B: 0.02
    initial: [0.1370, -0.0015, -0.3517, 0.0]
  # The controller's design model (the nominal plant); its own motion is not used.
  nominal: {type: tlip}
  idle: {type: constant, value: 0}
  noise: {type: noise, power: [1e-8, 1e-6, 1e-8, 1e-6], period: 0.01, seed: seed}
  sensed: {type: sum}
  sample: {type: zero_order_hold, period: 0.01}
  controller:
    type: lqr
    plant: nominal
    fix: {theta2: -20 deg}
    Q: [10, 0.1, 10, 0.1]
    R: 1
  excite: {type: pulse, low: -0.3, high: 0.3, period: 1.0}
  command: {type: sum}
  drive: {type: zero_order_hold, period: 0.01}
wires:
  - idle.out -> nominal.V
  - plant.x -> sensed.in0
  - noise.out -> sensed.in1
  - sensed.out -> sample.in
  - sample.out -> controller.x
  - controller.u -> command.in0
  - excite.out -> command.in1
  - command.out -> drive.in
  - drive.out -> plant.V
log: [drive.out, sample.out, plant.x]
simulation:
  t_end: 4 s
  dt_out: 0.01 s
  solver: {method: bdf, rtol: 1e-9, atol: 1e-11}
