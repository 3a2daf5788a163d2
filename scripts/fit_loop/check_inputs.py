#!/usr/bin/env python3
# usage: check_inputs.py RT_LOG EMULATOR_LOG (docs/fit.md, "In the loop").
# For every rig tick m, the command the fit's rig clock takes as applied after tick m (the one
# frame m+1 names, else the last host row that read a frame up to m) against the voltage the
# emulator applied at tick m+1 (its own log). Prints the ticks where they differ.
# For a log with rig.tick (rows on the rig's ticks) the same check is made by
# tests/hwio/rig_fit_loop_test.cc (check_retimed) on the fit's own re-timed rows; this script
# reads the frames' sequence numbers as ticks, as the fit does without rig.tick.
import csv, sys
def read(path):
    lines = [l for l in open(path).read().splitlines() if not l.startswith('#')]
    rows = list(csv.reader(lines)); return rows[0], [[float(x) for x in r] for r in rows[1:]]
rh, rr = read(sys.argv[1]); ph, pr = read(sys.argv[2])
c = {n: rh.index(n) for n in ('rig.sequence', 'rig.applied', 'rig.command_sequence', 'rig.command.plant.V[0]', 't')}
seqc, volt, apc = ph.index('firmware.sequence'), ph.index('firmware.applied.plant.V[0]'), ph.index('firmware.applied_command')
erow = {}
for i, r in enumerate(pr): erow.setdefault(int(r[seqc]), i)
seq = [int(r[c['rig.sequence']]) for r in rr]
first, last = seq[0], max(seq)
firstread, lastrow, row = {}, {}, 0
for m in range(first, last + 1):
    while row + 1 < len(rr) and seq[row + 1] <= m:
        row += 1
        if seq[row] == m and m not in firstread and seq[row - 1] != m: firstread[m] = row
    if m == first: firstread[m] = 0
    lastrow[m] = row
sent = {int(r[c['rig.command_sequence']]): k for k, r in enumerate(rr)}
bad = unnamed = 0
for m in range(first, last):
    nxt = firstread.get(m + 1)
    said = -1
    if nxt is not None and rr[nxt][c['rig.applied']] >= 0:
        j = sent.get(int(rr[nxt][c['rig.applied']]))
        if j is not None and j < nxt: said = j
    use = said if said >= 0 else lastrow[m]
    if said < 0: unnamed += 1
    e = erow.get(m + 1)
    if e is None: continue
    d = rr[use][c['rig.command.plant.V[0]']] - pr[e][volt]
    if abs(d) > 0.6e-4:
        bad += 1
        if bad <= 15: print('tick', m, 'named' if said >= 0 else 'assumed', 'fit uses %.4f, emulator applied %.4f at its row %d (t %.3f)' % (rr[use][c['rig.command.plant.V[0]']], pr[e][volt], e, pr[e][1]), 'frame read:', nxt is not None)
print('ticks', last - first, 'unnamed', unnamed, 'wrong command', bad)
