# yaml-language-server: $schema=../../docs/schema/diagram.schema.json
rigflow: 1
name: dc_motor_servo_unstable
description: >
  examples/servo/dc_motor_servo.yaml with the gains of issue 19's unstable servo (Kp = 4, Ki = 40,
  Kd = 0.05): the closed loop's pole pair +0.0519 +- 4.38i lies in the right half-plane
  (eigenvalues of the 5 x 5 A by numpy: tests/diagrams/reference/dc_motor_servo_reference.py).
  tests/cli/loop_report_test.cc asserts that rigflow linearize says so, naming the pair.
parameters:
  J: 0.01    # kg m^2
  b: 0.1     # N m s
  K: 0.05    # N m/A = V s
  R: 1       # ohm
  L: 0.01    # H
  Kp: 4
  Ki: 40
  Kd: 0.05
  N: 100     # 1/s, the derivative filter's bandwidth
blocks:
  reference: {type: step, time: 0.5 s, after: 1}
  error: {type: sum, signs: +-}
  proportional: {type: gain, k: Kp}
  integral_of_error: {type: integrator}
  integral: {type: gain, k: Ki}
  rate: {type: derivative, time_constant: 1/N}
  derivative: {type: gain, k: Kd}
  pid: {type: sum, signs: ++-}
  drive: {type: saturation, lower: -12, upper: 12}
  motor:
    type: state_space
    A: [[0, 1, 0], [0, -b/J, K/J], [0, -K/L, -R/L]]
    B: [[0], [0], [1/L]]
    C: [[1, 0, 0]]
wires:
  - reference.out -> error.in0
  - motor.out -> error.in1
  - error.out -> proportional.in
  - error.out -> integral_of_error.in
  - integral_of_error.out -> integral.in
  - motor.out -> rate.in
  - rate.out -> derivative.in
  - proportional.out -> pid.in0
  - integral.out -> pid.in1
  - derivative.out -> pid.in2
  - pid.out -> drive.in
  - drive.out -> motor.in
log: [reference.out, motor.out, drive.out]
simulation:
  t_end: 15 s
  dt_out: 1 ms
