# yaml-language-server: $schema=../docs/schema/diagram.schema.json
rigflow: 1
name: harmonic_oscillator
description: >
  Undamped harmonic oscillator x'' = -omega^2 x, built from two integrators in a ring closed by
  a gain. Analytic solution: x = x0 cos(omega t) + (v0/omega) sin(omega t),
  v = -x0 omega sin(omega t) + v0 cos(omega t); the energy v^2/2 + omega^2 x^2/2 is constant.
parameters:
  omega: 2*pi      # rad/s: a period of 1 s
  x0: 1 m
  v0: 0.5 m/s
blocks:
  # velocity' = acceleration, position' = velocity: no direct feedthrough anywhere, so the
  # ring position -> spring -> velocity -> position is not an algebraic loop.
  velocity: {type: integrator, x0: v0}
  position: {type: integrator, x0: x0}
  spring:   {type: gain, k: -omega^2}      # acceleration = -omega^2 x
wires:
  - spring.out -> velocity.in
  - velocity.out -> position.in
  - position.out -> spring.in
log: [position.out, velocity.out]
simulation:
  t_end: 10 s      # ten periods
  dt_out: 0.01 s
  solver: {method: bdf, rtol: 1e-9, atol: 1e-12}
