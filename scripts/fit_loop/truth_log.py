#!/usr/bin/env python3
# usage: truth_log.py RT_LOG EMULATOR_LOG OUT (docs/fit.md, "In the loop").
# Replaces an rt log's sensor columns by the emulator's true state at the tick each frame sampled
# (the computed tick before the one that sent it), to separate model/timing error from noise.
# Also reports the sensor noise realisation: its standard deviation and lag-1 autocorrelation.
import csv, sys, math
rt_path, plant_path, out_path = sys.argv[1:4]
def read(path):
    lines = open(path).read().splitlines()
    meta = [l for l in lines if l.startswith('#')]
    rows = list(csv.reader([l for l in lines if not l.startswith('#')]))
    return meta, rows[0], rows[1:]
meta, rh, rr = read(rt_path)
_, ph, pr = read(plant_path)
seq = ph.index('firmware.sequence'); first = {}
for i, r in enumerate(pr):
    first.setdefault(int(float(r[seq])), i)
rseq = rh.index('rig.sequence')
noise = {j: [] for j in range(4)}
for r in rr:
    s = int(float(r[rseq]))
    e = first.get(s)
    if e is None or e == 0: continue
    for j in range(4):
        c = rh.index('rig.sensor.plant.x[%d]' % j)
        truth = float(pr[e - 1][ph.index('plant.x[%d]' % j)])
        noise[j].append(float(r[c]) - truth)
        r[c] = repr(truth)
for j in range(4):
    n = noise[j]; m = sum(n) / len(n)
    sd = math.sqrt(sum((x - m) ** 2 for x in n) / len(n))
    ac = sum((n[i] - m) * (n[i + 1] - m) for i in range(len(n) - 1)) / (len(n) * sd * sd)
    ac4 = sum((n[i] - m) * (n[i + 4] - m) for i in range(len(n) - 4)) / (len(n) * sd * sd)
    big = max(abs(x - m) for x in n)
    print('x[%d]: noise mean %.3g sd %.3g lag-1 autocorrelation %.3f lag-4 %.3f max |dev| %.1f sd' % (j, m, sd, ac, ac4, big / sd))
with open(out_path, 'w') as f:
    for l in meta: f.write(l + '\n')
    w = csv.writer(f, lineterminator='\n'); w.writerow(rh); w.writerows(rr)
