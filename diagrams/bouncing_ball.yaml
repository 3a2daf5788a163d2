# yaml-language-server: $schema=../docs/schema/diagram.schema.json
rigflow: 1
name: bouncing_ball
description: >
  A ball dropped from height h onto a floor at x = 0 with coefficient of restitution e.
  Each impact is a zero crossing located by CVODE, after which v <- -e v. Closed form:
  first impact at t1 = sqrt(2 h / g) with speed v1 = sqrt(2 g h); the k-th rebound leaves at
  speed e^k v1 and flies for 2 e^k v1 / g, so impact k+1 is at
  t1 + (2 v1 / g) (e + e^2 + ... + e^k). The series converges (to t1 + 2 v1 e / (g (1 - e))):
  infinitely many bounces in finite time. The ball is declared at rest once a rebound is
  slower than rest_speed, instead of chattering.
parameters:
  g: 9.81 m/s^2
  h: 1 m
  e: 0.8
blocks:
  gravity: {type: constant, value: -g}
  ball:    {type: second_order_integrator, x0: h, v0: 0, lower: 0 m, restitution: e,
            rest_speed: 1e-3 m/s}
wires:
  - gravity.out -> ball.a
log: [ball.x, ball.v]
simulation:
  t_end: 6 s       # the series converges at 4.06 s; the ball rests from then on
  dt_out: 0.01 s
  # The last bounces before rest are only ~5e-8 m high: an absolute tolerance near that size
  # would shift their impact times by atol / speed (about 3e-8 s in all with atol 1e-12), so
  # atol is set far below the smallest bounce.
  solver: {method: bdf, rtol: 1e-9, atol: 1e-14}
