#!/usr/bin/env python3
# usage: exact_input.py RT_LOG EMULATOR_LOG OUT   (docs/fit.md, "What the HIL test asserts")
# Writes a copy of an rt log whose command column holds the voltage the emulator applied for each
# command frame (its own log, matched by the command's sequence number): the quantised value.
import csv, sys
rt_path, plant_path, out_path = sys.argv[1:]
lines = open(rt_path).read().splitlines(keepends=True)
head = [l for l in lines if l.startswith('#')]
body = [l for l in lines if not l.startswith('#')]
rows = list(csv.reader(body))
h = rows[0]
pl = [r for r in csv.reader(l for l in open(plant_path) if not l.startswith('#'))]
hp = pl[0]
fa, fv = hp.index('firmware.applied_command'), hp.index('firmware.applied.plant.V[0]')
applied = {int(float(r[fa])): r[fv] for r in pl[1:]}
cs, cv = h.index('rig.command_sequence'), h.index('rig.command.plant.V[0]')
n = 0
for r in rows[1:]:
    s = int(float(r[cs]))
    if s in applied:
        r[cv] = applied[s]; n += 1
with open(out_path, 'w', newline='') as f:
    f.writelines(head)
    csv.writer(f, lineterminator='\n').writerows(rows)
print(n, 'of', len(rows) - 1, 'commands replaced', file=sys.stderr)
