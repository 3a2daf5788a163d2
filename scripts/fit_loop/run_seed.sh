#!/usr/bin/env bash
# usage: run_seed.sh BUILD_DIR SEED [WORK_DIR]   (docs/fit.md, "In the loop")
# One run of the HIL fit pipeline of tests/hwio/rig_fit_loop_test.cc for one noise seed, as the
# test runs it: rt (the nominal pendulum diagram, --twin, 5 s) against the emulator
# (tests/hwio/rigs/tlip_fit_plant.yaml with `seed` set), again (five attempts at most) while
# the emulator skipped more than 5 periods or the host read more than 50 frames twice, then
# `rigflow fit` of Jm, Kt, B on the rt log. Prints one line:
#   seed S load L skipped K rereads R z Jm Kt B d2 D
# with z = (estimate - truth) / standard error and D = z' C^-1 z (C the fit's correlation
# matrix). The logs stay in WORK_DIR (default
# /tmp/fit-loop-SEED): rt.csv, plant.csv (the emulator's), fit.out.
# For busy runs (docs/fit.md, "Busy runs"): MAX_SKIPS (default 5) is the emulator's skipped
# periods a run may have before it is run again, and EMULATOR_FLAGS is added to the emulator's
# command line (--no-realtime lets busy loops beside it make it skip periods).
set -euo pipefail
build=$(cd "$1" && pwd)
seed=$2
work=${3:-/tmp/fit-loop-$seed}
root=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$work"
# Ports of this process's own (like the test's private_rig), so runs in parallel do not meet.
base=$((20000 + ($$ % 20000) * 2))
sed -e "s/\bport: [0-9][0-9]*/port: $base/" -e "s/host_port: [0-9][0-9]*/host_port: $((base + 1))/" \
  "$root/tests/hwio/rigs/tlip_fit_rig.yaml" > "$work/rig.yaml"
sed -e "s/^  seed: 1$/  seed: $seed/" "$root/tests/hwio/rigs/tlip_fit_plant.yaml" > "$work/plant.yaml"

for attempt in 1 2 3 4 5; do
  rm -f "$work/rt.err"
  "$build/rigflow" rt "$root/diagrams/tlip_momentum.yaml" --rig "$work/rig.yaml" --duration 5 \
    --log "$work/rt.csv" --connect-timeout 60 --twin > "$work/rt.out" 2> "$work/rt.err" &
  rt=$!
  for _ in $(seq 600); do grep -q "waiting for the rig" "$work/rt.err" 2>/dev/null && break; sleep 0.1; done
  "$build/rigflow" rig-emulator ${EMULATOR_FLAGS:-} --rig "$work/rig.yaml" --plant "$work/plant.yaml" --duration 6.5 \
    --log "$work/plant.csv" > "$work/emulator.out" 2> "$work/emulator.err"
  status=0
  wait $rt || status=$?
  skipped=$(sed -n 's/.*skipped periods \([0-9]*\).*/\1/p' "$work/emulator.out" | head -1)
  rereads=$(python3 -c "
import csv, sys
rows = [r for r in csv.reader(l for l in open(sys.argv[1]) if not l.startswith('#'))]
c = rows[0].index('rig.sequence')
print(sum(rows[k][c] == rows[k - 1][c] for k in range(2, len(rows))))" "$work/rt.csv")
  if [ "$status" = 0 ] && [ "${skipped:-99}" -le "${MAX_SKIPS:-5}" ] && [ "$rereads" -le 50 ]; then break; fi
  echo "seed $seed attempt $attempt: rt exit $status, emulator skipped $skipped, host re-read $rereads; again" >&2
done
load=$(cut -d' ' -f1 /proc/loadavg)
"$build/rigflow" fit "$root/diagrams/tlip_momentum.yaml" --data "$work/rt.csv" --rig "$work/rig.yaml" \
  --param plant.Jm --param plant.Kt --param plant.B --segment 0.5 --delay 0.002 --decimate 4 \
  --out "$work/fitted.yaml" > "$work/fit.out"
python3 - "$work/fit.out" "$seed" "$load" "$skipped" "$rereads" <<'PY'
import re, sys
report, seed, load, skipped, rereads = sys.argv[1:]
text = open(report).read()
truth = {"plant.Jm": 0.018, "plant.Kt": 2.6874, "plant.B": 0.02}
z = []
for key, value in truth.items():
    m = re.search(r"^" + re.escape(key) + r" +\S+ +(\S+) +(\S+) +\[", text, re.M)
    z.append((float(m.group(1)) - value) / float(m.group(2)))
rows = re.search(r"correlation: *\n.*\n(.*)\n(.*)\n(.*)\n", text).groups()
c = [[float(x) for x in row.split()[1:4]] for row in rows]
# d^2 = z' C^-1 z by Gaussian elimination on [C | z] (C symmetric positive definite, 3 x 3).
a = [c[i][:] + [z[i]] for i in range(3)]
for i in range(3):
    for j in range(i + 1, 3):
        f = a[j][i] / a[i][i]
        a[j] = [a[j][k] - f * a[i][k] for k in range(4)]
y = [0.0] * 3
for i in (2, 1, 0):
    y[i] = (a[i][3] - sum(a[i][k] * y[k] for k in range(i + 1, 3))) / a[i][i]
d2 = sum(z[i] * y[i] for i in range(3))
print("seed %s load %s skipped %s rereads %s z %.2f %.2f %.2f d2 %.2f" % (seed, load, skipped, rereads, *z, d2))
PY
