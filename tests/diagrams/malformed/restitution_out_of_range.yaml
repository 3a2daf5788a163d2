rigflow: 1
blocks:
  gravity: {type: constant, value: -9.81}
  ball: {type: second_order_integrator, x0: 1, lower: 0, restitution: 1.2}
wires: [gravity.out -> ball.a]
