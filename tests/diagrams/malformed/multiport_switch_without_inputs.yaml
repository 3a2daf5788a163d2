rigflow: 1
name: mode_select
blocks:
  mode: {type: constant, value: 1}
  pick: {type: multiport_switch, inputs: 0}
wires:
  - mode.out -> pick.control
