# yaml-language-server: $schema=../docs/schema/diagram.schema.json
rigflow: 1
name: tlip_switching
description: >
  Paper 000, section III.4 and Fig. 6: after a push the pendulum stands on one edge, its waist
  held at theta2 = -20 deg by a simple servo, and swings towards the supporting edge. When its
  centre of mass passes over the edge with theta1' < 0, the supervisor evaluates the
  distinctive value of equation (19) (the paper's coefficients 63.5, 10.2, 24.9, 4.7, about the
  exact equilibrium of equation (4)). Below the threshold 1.86 rad/s (= 107.5 deg/s) it hands
  the waist motor to the momentum LQR of equation (6); otherwise the momentum strategy cannot
  catch the pendulum and it enters "step_needed" (a change of foot placement, not modelled:
  the servo keeps the waist and the pendulum falls). Set a different push with
  --set plant.initial=[...].
parameters:
  gyro_range: 100 deg/s
  # theta1' just after the push (rad/s): -0.15 is caught by the momentum LQR, -0.25 is not
  push_rate: -0.15
blocks:
  plant:
    type: tlip
    initial: [0.1556, push_rate, -20 deg, 0]
  # Fig. 4: the gyro saturates on the theta1' channel.
  gyro: {type: saturation, lower: -gyro_range, upper: gyro_range}
  measured: {type: mux, inputs: 4}
  # The momentum controller of equation (6), designed about the trim of equation (4).
  balance:
    type: lqr
    plant: plant
    fix: {theta2: -20 deg}
    Q: [10, 0.1, 10, 0.1]
    R: 1
  # The waist servo while standing: V = -20 (theta2 + 20 deg) - 1 theta2' (a PD on the joint).
  hold:
    type: lqr
    K: [[0, 0, 20, 1]]
    x0: [0, 0, -20 deg, 0]
    u0: [0]
  supervisor:
    type: switch_supervisor
    inputs:
      x: [theta1, theta1_rate, theta2, theta2_rate]
      com: 1
    coefficients: [63.5, 10.2, 24.9, 4.7]     # equation (19) as printed
    operating_point_from: balance              # x0_1..x0_4: the exact equilibrium
    threshold: 1.86                            # rad/s, equation (19)
    expressions:
      # equation (19): sum of c_j |x_j - x_eq,j|
      distinct: "c1*abs(theta1 - x0_1) + c2*abs(theta1_rate - x0_2) + c3*abs(theta2 - x0_3) + c4*abs(theta2_rate - x0_4)"
    modes: [standing, momentum, step_needed]
    initial_mode: standing
    transitions:
      # Fig. 6: the centre of mass reaches the supporting edge while theta1' < 0
      - {from: standing, to: momentum, guard: "com <= 0 and theta1_rate < 0 and distinct < threshold"}
      - {from: standing, to: step_needed, guard: "com <= 0 and theta1_rate < 0 and distinct >= threshold"}
    commands: {standing: hold, momentum: balance, step_needed: hold}
wires:
  - plant.x[0] -> measured.in0
  - plant.x[1] -> gyro.in
  - gyro.out -> measured.in1
  - plant.x[2] -> measured.in2
  - plant.x[3] -> measured.in3
  - measured.out -> balance.x
  - measured.out -> hold.x
  - measured.out -> supervisor.x
  - plant.center_of_mass_angle -> supervisor.com
  - balance.u -> supervisor.balance
  - hold.u -> supervisor.hold
  - supervisor.out -> plant.V
log: [plant.x, plant.center_of_mass_angle, supervisor.distinct, supervisor.mode, supervisor.out]
simulation:
  t_end: 5 s
  dt_out: 0.01 s
  solver: {method: bdf, rtol: 1e-9, atol: 1e-11}
