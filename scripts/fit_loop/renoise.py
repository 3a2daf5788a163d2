#!/usr/bin/env python3
# usage: renoise.py TRUTH_LOG OUT SEED   (docs/fit.md, "In the loop")
# TRUTH_LOG: an rt log whose sensor columns truth_log.py replaced by the emulator's true states.
# Writes OUT with fresh Gaussian sensor noise of tlip_fit_plant.yaml's levels (1e-6 rad/sqrt(Hz)
# on the angles, 5e-6 (rad/s)/sqrt(Hz) on the rates, per 1 ms sample: 3.162e-5 and 1.581e-4),
# drawn with Python's random.Random(SEED), one draw per frame (a frame read twice gets the same
# value): the run's trajectory and commands with another noise realisation. Fitting OUT for
# many SEEDs shows whether the fit's standard errors hold on that trajectory, and so whether one
# run's error is its own noise's.
import csv, math, random, sys
truth_path, out_path, seed = sys.argv[1], sys.argv[2], int(sys.argv[3])
lines = open(truth_path).read().splitlines()
meta = [l for l in lines if l.startswith('#')]
rows = list(csv.reader([l for l in lines if not l.startswith('#')]))
header, body = rows[0], rows[1:]
sigma = [1e-6 / math.sqrt(1e-3), 5e-6 / math.sqrt(1e-3)] * 2
columns = [header.index('rig.sensor.plant.x[%d]' % j) for j in range(4)]
sequence = header.index('rig.sequence')
rng = random.Random(seed)
previous, draw = None, None
for r in body:
    if r[sequence] != previous:
        draw = [rng.gauss(0.0, s) for s in sigma]
        previous = r[sequence]
    for j, c in enumerate(columns):
        r[c] = repr(float(r[c]) + draw[j])
with open(out_path, 'w') as f:
    for l in meta:
        f.write(l + '\n')
    w = csv.writer(f, lineterminator='\n')
    w.writerow(header)
    w.writerows(body)
