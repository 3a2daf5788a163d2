#!/usr/bin/env python3
"""The fault-injected soak of the rig path (issue 8; docs/rig.md, "Soak").

Runs `rigflow rig-emulator` (the tlip plant) and `rigflow rt diagrams/tlip_momentum.yaml` on
UDP loopback at 1 kHz for the given time, the emulator injecting random faults: 1 % of the
sensor frames dropped, 0.1 % corrupted, now and then the sensor frames held back for longer
than the host's sensor time-out (delay-every), and one link cut (both directions, 1 s).

How it is scored. A hold or a cut crosses a threshold: rt must go to its safe state and exit 1
with "sensor time-out", and the firmware must be safe soon after (the host's safe commands,
or, when the link is cut, the firmware's own watchdog). The soak therefore runs in sessions:
each session starts an emulator (the pendulum back at Table 2's initial state, as an operator
would set it up again) and rt, and ends when rt exits; the next session starts at once, until
the time is up. Every session is checked:
  - no crash: rt exits 0 (its duration reached) or 1 (a threshold crossed), the emulator 0;
  - each log complete: one row per computed tick, ticks increasing by one except after a
    flagged overrun (skipped periods, as many as rt reports), "0 dropped" from the log ring;
  - every injected fault counted: over the sensor frames rt accepted (first to last sequence
    number), the frames the emulator dropped or corrupted equal rt's sequence gaps exactly,
    and rt's CRC errors equal the emulator's corruptions (plus any corrupted frames just
    outside that range that rt still read); no duplicates;
  - thresholds: each hold or cut that begins while the host is armed ends that session with
    rt's sensor time-out, and no session ends with a time-out that was not injected; after
    it the firmware is disarmed with the actuator at its safe value within the time-out (the
    watchdog, for the cut) plus 100 ms, and stays so;
  - the pendulum stays balanced (|theta1| < 0.6 rad) while the firmware is armed.
Exit status 0 when every check passes; the figures are printed either way.
"""
import argparse
import csv
import math
import os
import random
import re
import signal
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RIG = os.path.join(ROOT, "tests/hwio/rigs/tlip_udp_soak.yaml")
PLANT = os.path.join(ROOT, "diagrams/rigs/tlip_plant.yaml")
DIAGRAM = os.path.join(ROOT, "diagrams/tlip_momentum.yaml")
PERIOD = 1e-3
EMULATOR_EXTRA_SECONDS = 30  # the emulator outlives rt; the soak stops it when rt has exited
SENSOR_TIMEOUT, WATCHDOG = 0.200, 0.250  # as in the soak rig file
SAFE_MARGIN = 0.100  # s of scheduling slack allowed on top of a threshold
HOLD_LENGTH, CUT_LENGTH = 0.5, 1.0  # both well past the sensor time-out and the watchdog


def read_csv(path):
    with open(path, newline="") as f:
        reader = csv.reader(line for line in f if not line.startswith("#"))  # rt's log opens with # comments
        header = next(reader, None)
        if header is None:
            return {}, []
        rows = [row for row in reader]
    # A row shorter than the header is a line cut off mid-write: the log is not complete.
    complete = [list(map(float, row)) for row in rows if len(row) == len(header)]
    if len(complete) != len(rows):
        raise TruncatedLog(f"{path}: {len(rows) - len(complete)} row(s) cut short")
    return {name: i for i, name in enumerate(header)}, complete


class TruncatedLog(Exception):
    pass


def unwrap(values):
    """uint16 sequence numbers -> increasing integers (consecutive values differ by < 32768)."""
    out, offset, previous = [], 0, None
    for v in values:
        v = int(v)
        if previous is not None and v < previous and previous - v > 32768:
            offset += 65536
        out.append(v + offset)
        previous = v
    return out


def above_first(frame, faulty):
    """The first frame after `frame` that was neither dropped nor corrupted."""
    frame += 1
    while frame in faulty:
        frame += 1
    return frame


class Session:
    def __init__(self, index, directory, faults, duration):
        self.index, self.dir, self.faults, self.duration = index, directory, faults, duration
        self.problems, self.notes = [], []
        self.figures = {}

    def path(self, name):
        return os.path.join(self.dir, name)

    def fail(self, message):
        self.problems.append(f"session {self.index}: {message}")


def run_session(rigflow, session, no_realtime):
    os.makedirs(session.dir, exist_ok=True)
    extra = ["--no-realtime"] if no_realtime else []
    with open(session.path("emulator.out"), "w") as out, open(session.path("emulator.err"), "w") as err:
        emulator = subprocess.Popen(
            [rigflow, "rig-emulator", "--rig", RIG, "--plant", PLANT, "--duration", f"{session.duration + EMULATOR_EXTRA_SECONDS:.3f}",
             "--log", session.path("plant.csv"), "--fault", session.faults] + extra, stdout=out, stderr=err)
    time.sleep(0.2)
    with open(session.path("rt.out"), "w") as out, open(session.path("rt.err"), "w") as err:
        rt = subprocess.run(
            [rigflow, "rt", DIAGRAM, "--rig", RIG, "--duration", f"{session.duration:.3f}", "--log",
             session.path("rt.csv")] + extra, stdout=out, stderr=err)
    session.rt_exit = rt.returncode
    time.sleep(WATCHDOG + SAFE_MARGIN + 0.1)  # the firmware's watchdog must get its chance, after a cut
    emulator.send_signal(signal.SIGTERM)
    try:
        session.emulator_exit = emulator.wait(timeout=20)
    except subprocess.TimeoutExpired:
        emulator.kill()
        session.emulator_exit = emulator.wait()


def check_log_complete(session, name, columns, rows, printed, run_seconds):
    """One row per computed tick; gaps only after flagged overruns, as many as were skipped.

    When the last row itself overran, the periods it skipped come after it and leave no gap:
    the printed count may exceed the gaps then, by at least one and by no more than the ticks
    left before the run's end (`run_seconds`)."""
    if not rows:
        session.fail(f"{name}: empty log")
        return
    tick, overrun = columns["tick"], columns["overrun"]
    skipped = 0
    for previous, row in zip(rows, rows[1:]):
        step = int(row[tick]) - int(previous[tick])
        if step < 1 or (step > 1 and previous[overrun] != 1):
            session.fail(f"{name}: tick {int(previous[tick])} is followed by tick {int(row[tick])}")
            return
        skipped += step - 1
    m = re.search(r"log: (\d+) records written, (\d+) dropped", printed)
    if not m:
        session.fail(f"{name}: no log statistics printed")
        return
    if int(m.group(1)) != len(rows) or int(m.group(2)) != 0:
        session.fail(f"{name}: {len(rows)} rows in the log, but printed '{m.group(0)}'")
    m = re.search(r"skipped periods (\d+)", printed)
    after_last = int(m.group(1)) - skipped if m else None
    if rows[-1][overrun] == 1:
        left = round(run_seconds / PERIOD) - int(rows[-1][tick])  # the run's last tick is duration / period
        consistent = after_last is not None and 1 <= after_last <= left
    else:
        consistent = after_last == 0
    if not consistent:
        session.fail(f"{name}: {skipped} ticks missing from the log, printed {m.group(0) if m else 'nothing'}"
                     + (" (the last row overran)" if rows[-1][overrun] == 1 else ""))
    session.figures[name + "_rows"] = len(rows)
    session.figures[name + "_overruns"] = sum(1 for r in rows if r[overrun] == 1)


def check_session(session):
    rt_out, rt_err = open(session.path("rt.out")).read(), open(session.path("rt.err")).read()
    emu_out = open(session.path("emulator.out")).read()
    if session.rt_exit not in (0, 1):
        session.fail(f"rt exited with {session.rt_exit} (a crash?): {rt_err[-500:]}")
    if session.emulator_exit != 0:
        session.fail(f"the emulator exited with {session.emulator_exit}: {open(session.path('emulator.err')).read()[-500:]}")
    if not os.path.exists(session.path("rt.csv")) or not os.path.exists(session.path("plant.csv")):
        session.fail("a log is missing")
        return
    try:
        rc, rrows = read_csv(session.path("rt.csv"))
        pc, prows = read_csv(session.path("plant.csv"))
    except TruncatedLog as e:
        session.fail(f"a log is not complete: {e}")
        return
    check_log_complete(session, "rt", rc, rrows, rt_out, session.duration)
    check_log_complete(session, "emulator", pc, prows, emu_out, session.duration + EMULATOR_EXTRA_SECONDS)
    if not rrows or not prows:
        return

    # ---- the emulator's frames: sequence number -> cumulative fault counters ----
    seq = unwrap(r[pc["firmware.sequence"]] for r in prows)
    dropped = [r[pc["firmware.dropped"]] for r in prows]
    corrupted = [r[pc["firmware.corrupted"]] for r in prows]
    row_of = {}
    for i, s in enumerate(seq):
        row_of.setdefault(s, i)
    faulty, corrupt_frames = set(), set()  # frames dropped or corrupted as they were made
    for i in range(1, len(prows)):
        if seq[i] != seq[i - 1]:
            if dropped[i] > dropped[i - 1] or corrupted[i] > corrupted[i - 1]:
                faulty.add(seq[i])
            if corrupted[i] > corrupted[i - 1]:
                corrupt_frames.add(seq[i])

    # ---- rt's range of sensor frames: from the one accepted by its first logged tick to the
    # last; counters are compared as differences between its first and last log rows ----
    # The comparison starts at rt's second tick: its first tick drains the frames queued since
    # its first frame (pre-flight, heartbeats), and when that wait is long (a machine stall) the
    # socket's receive buffer overflows and the kernel drops frames that were never injected
    # faults. rt counts those too (as lost); they are reported apart.
    hseq = unwrap(r[rc["rig.sequence"]] for r in rrows)
    if len(rrows) > 1:
        session.figures["startup_lost"] = int(rrows[1][rc["rig.lost"]] - rrows[0][rc["rig.lost"]])
        rrows, hseq = rrows[1:], hseq[1:]
    first_row, last_row = rrows[0], rrows[-1]
    delta = lambda name: int(last_row[rc[name]]) - int(first_row[rc[name]])
    frames, lost, crc = delta("rig.frames"), delta("rig.lost"), delta("rig.crc_errors")
    first, last = hseq[0], hseq[-1]
    if last - first != frames + lost:
        session.fail(f"rt's sequence numbers {first}..{last} do not add up to {frames} frames and {lost} lost")
    # The emulator's frame numbers are the host's unwrapped from the same start (both < 65536
    # frames into the session when rt begins).
    shift = 0
    while first + shift not in row_of and shift < 10 * 65536:
        shift += 65536
    first_frame, last_frame = first + shift, last + shift
    if first_frame not in row_of or last_frame not in row_of:
        session.fail(f"rt's frames {first}..{last} are not among the emulator's")
        return
    a, b = row_of[first_frame], row_of[last_frame]
    injected_lost = int(dropped[b] - dropped[a] + corrupted[b] - corrupted[a])
    # A row counts the faults of the frame it made; frames a and b were delivered, so the
    # differences count exactly the frames strictly between them.
    injected_corrupt = int(corrupted[b] - corrupted[a])
    if lost != injected_lost:
        session.fail(f"rt counted {lost} lost sensor frames; the emulator dropped or corrupted {injected_lost} of those "
                     f"it sent between rt's first and last")
    # Corrupted frames just outside the range that rt read: the runs of faulty frames next to it.
    above = above_first(last_frame, faulty)
    # (those right after the first were possibly counted before the first row already).
    early = sum(1 for n in range(first_frame + 1, above_first(first_frame, faulty)) if n in corrupt_frames)
    late = sum(1 for n in range(last_frame + 1, above) if n in corrupt_frames)
    if not injected_corrupt - early <= crc <= injected_corrupt + late:
        session.fail(f"rt counted {crc} CRC errors; the emulator corrupted {injected_corrupt} frames in rt's range "
                     f"(-{early}/+{late} at its edges)")
    m = re.search(r"(\d+) duplicated or late", rt_out)
    if not m or int(m.group(1)) != 0:
        session.fail(f"rt reports duplicated or late frames, none were injected: {m.group(0) if m else rt_out[-300:]}")
    session.figures.update(frames=frames, lost=lost, crc=crc, injected_dropped=int(dropped[b] - dropped[a]),
                           injected_corrupted=injected_corrupt)

    # ---- thresholds: holds and cuts that began while the host was armed ----
    t, armed = pc["t"], pc["firmware.armed"]
    applied = pc["firmware.applied.plant.V[0]"]
    theta1 = pc["plant.x[0]"]
    events = []
    for name, column in (("hold", pc["firmware.holding"]), ("cut", pc["firmware.cut"])):
        for i in range(1, len(prows)):
            if prows[i][column] == 1 and prows[i - 1][column] == 0:
                events.append((prows[i][t], name, i, prows[i - 1][armed] == 1))
    events.sort()
    session.figures["holds"] = sum(1 for e in events if e[1] == "hold")
    session.figures["cuts"] = sum(1 for e in events if e[1] == "cut")
    session.figures["armed_cuts"] = sum(1 for e in events if e[1] == "cut" and e[3])
    live = [e for e in events if e[3]]
    timed_out = session.rt_exit == 1 and "sensor time-out" in rt_err
    crossed = None
    if live:
        start, name, i, _ = live[0]
        # A window that opened too close to the end of a run that reached its duration: not crossed.
        last_armed = max((r[t] for r in prows if r[armed] == 1), default=-1)
        if session.rt_exit == 0 and start > last_armed - SENSOR_TIMEOUT - SAFE_MARGIN:
            session.notes.append(f"session {session.index}: a {name} at {start:.3f} s came as the run ended")
        else:
            crossed = (start, name, i)
    if crossed and not timed_out:
        session.fail(f"a {crossed[1]} began at {crossed[0]:.3f} s while armed, but rt did not stop with a sensor "
                     f"time-out (exit {session.rt_exit}): {rt_err[-300:]}")
    # A stall of the machine (this virtual machine's vCPUs are sometimes held ~0.1 s) can keep
    # the emulator from sending for longer than the time-out: a real crossing, not injected.
    # It counts as one when the emulator's own log shows it woke that late.
    stall = max((r[pc["lateness"]] for r in prows), default=0.0)
    if timed_out and not crossed:
        if stall >= 0.5 * SENSOR_TIMEOUT:
            session.notes.append(f"session {session.index}: a sensor time-out from a machine stall (the emulator "
                                 f"woke {stall * 1e3:.0f} ms late); rt stopped safely")
            session.figures["stalls"] = 1
        else:
            session.fail(f"rt stopped with a sensor time-out that was not injected: {rt_err[-300:]}")
    if session.rt_exit == 1 and not timed_out:
        session.fail(f"rt failed for another reason: {rt_err[-300:]}")
    if timed_out and "actuators set to their safe values" not in rt_err:
        session.fail("rt did not say it set the actuators safe")
    end_of_control = len(prows)
    if crossed and timed_out:
        start, name, i = crossed
        limit = (WATCHDOG if name == "cut" else SENSOR_TIMEOUT) + SAFE_MARGIN
        safe_row = next((j for j in range(i, len(prows)) if prows[j][armed] == 0 and prows[j][applied] == 0), None)
        if safe_row is None:
            session.fail(f"the firmware never went safe after the {name} at {start:.3f} s")
        else:
            delay = prows[safe_row][t] - start
            session.figures["safe_after"] = (name, delay)
            if delay > limit:
                session.fail(f"the firmware went safe {delay * 1e3:.1f} ms after the {name}, more than {limit * 1e3:.0f} ms")
            rearmed = [j for j in range(safe_row, len(prows)) if prows[j][armed] == 1 or prows[j][applied] != 0]
            if rearmed:
                session.fail(f"the firmware was armed again at {prows[rearmed[0]][t]:.3f} s after going safe")
            if name == "cut" and prows[-1][pc["firmware.watchdog_trips"]] < 1:
                session.fail("the link was cut but the firmware's watchdog never tripped")
        end_of_control = i
    worst = max((abs(r[theta1]) for r in prows[:end_of_control] if r[armed] == 1), default=0.0)
    session.figures["worst_theta1"] = worst
    if worst >= 0.6:
        session.fail(f"the pendulum fell while armed (|theta1| reached {worst:.3f} rad)")
    session.figures["ended"] = "time-out" if timed_out else f"exit {session.rt_exit}"
    m = re.search(r"wake-up lateness: p50 ([0-9.]+) us, p99 ([0-9.]+) us, p99.9 ([0-9.]+) us, max ([0-9.]+) us", rt_out)
    if m:
        session.figures["lateness"] = tuple(map(float, m.groups()))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seconds", type=float, default=600.0, help="soak length (default 600)")
    parser.add_argument("--build", default=os.path.join(ROOT, "build"), help="build directory with rigflow")
    parser.add_argument("--out", default=None, help="directory for the logs (default BUILD/soak)")
    parser.add_argument("--seed", type=int, default=1, help="seeds the faults and the cut's time")
    parser.add_argument("--no-realtime", action="store_true", help="pass --no-realtime to both processes")
    args = parser.parse_args()
    rigflow = os.path.join(os.path.abspath(args.build), "rigflow")
    if not os.access(rigflow, os.X_OK):
        sys.exit(f"soak: {rigflow} is not built")
    out = os.path.abspath(args.out or os.path.join(args.build, "soak"))
    os.makedirs(out, exist_ok=True)
    chooser = random.Random(args.seed)
    total = args.seconds
    hold_every = max(8.0, total / 4)  # mean armed time between holds
    cut_at = chooser.uniform(0.5, 0.8) * total  # soak time of the one link cut
    base = f"drop=0.01,corrupt=0.001,delay-every={hold_every:g}:{HOLD_LENGTH:g}"
    print(f"soak: {total:g} s at 1 kHz on UDP loopback; faults {base}, one cut of {CUT_LENGTH:g} s at about "
          f"{cut_at:.1f} s; logs in {out}", flush=True)
    begin = time.monotonic()
    sessions, cut_done = [], False
    while True:
        elapsed = time.monotonic() - begin
        remaining = total - elapsed
        if remaining < 2.0 and sessions:
            break
        remaining = max(remaining, 2.0)
        faults = f"{base},seed={args.seed * 1000 + len(sessions)}"
        if not cut_done:
            cut_in = max(cut_at - elapsed, 2.0)  # after the host has armed
            if cut_in < remaining - 1.0:
                faults += f",cut={cut_in:.3f}:{CUT_LENGTH:g}"
        session = Session(len(sessions), os.path.join(out, f"session{len(sessions):02d}"), faults, remaining)
        started = time.monotonic()
        run_session(rigflow, session, args.no_realtime)
        check_session(session)
        # Done once the emulator's log shows the cut beginning while the host was armed. A
        # session that a hold ended before its cut (the emulator outlives rt a little, so the
        # cut may still begin, disarmed) gets the cut again in the next session.
        if session.figures.get("armed_cuts", 0) > 0:
            cut_done = True
        f = session.figures
        print(f"session {session.index}: {time.monotonic() - started:6.1f} s, ended by {f.get('ended', '?')}, "
              f"{f.get('rt_rows', 0)} ticks, {f.get('frames', 0)} frames; injected {f.get('injected_dropped', 0)} "
              f"dropped, {f.get('injected_corrupted', 0)} corrupted; rt counted {f.get('lost', 0)} lost, "
              f"{f.get('crc', 0)} CRC errors; holds {f.get('holds', 0)}, cuts {f.get('cuts', 0)}"
              + (f"; safe {f['safe_after'][1] * 1e3:.0f} ms after the {f['safe_after'][0]}" if "safe_after" in f else "")
              + ("" if not session.problems else "  FAILED"), flush=True)
        for line in session.problems + session.notes:
            print("  " + line)
        sessions.append(session)
    problems = [p for s in sessions for p in s.problems]
    total_of = lambda key: sum(s.figures.get(key, 0) for s in sessions)
    print(f"soak: {len(sessions)} sessions in {time.monotonic() - begin:.1f} s; {total_of('rt_rows')} rt ticks "
          f"({total_of('rt_overruns')} overruns), {total_of('frames')} sensor frames accepted")
    print(f"soak: injected {total_of('injected_dropped')} dropped + {total_of('injected_corrupted')} corrupted in rt's "
          f"ranges; rt counted {total_of('lost')} lost, {total_of('crc')} CRC errors")
    print(f"soak: frames lost between rt's first and second tick (not compared): {total_of('startup_lost')}")
    print(f"soak: thresholds crossed: {total_of('holds')} holds, {total_of('cuts')} cuts "
          f"({total_of('armed_cuts')} while armed); "
          f"rt sensor time-outs: {sum(1 for s in sessions if s.figures.get('ended') == 'time-out')}")
    safe = [s.figures["safe_after"][1] for s in sessions if "safe_after" in s.figures]
    if safe:
        print(f"soak: firmware safe after a threshold: max {max(safe) * 1e3:.1f} ms")
    lateness = [s.figures["lateness"] for s in sessions if "lateness" in s.figures]
    if lateness:
        print(f"soak: rt wake-up lateness, worst session: p99 {max(l[1] for l in lateness):.1f} us, "
              f"max {max(l[3] for l in lateness):.1f} us")
    print(f"soak: pendulum |theta1| while armed at most {max(s.figures.get('worst_theta1', 0) for s in sessions):.3f} rad")
    if total >= 20 and total_of("armed_cuts") != 1:
        problems.append(f"the soak should have had exactly one link cut while armed, it had {total_of('armed_cuts')}")
    if problems:
        print(f"soak: FAILED ({len(problems)} problem(s))")
        for p in problems:
            print("  " + p)
        return 1
    print("soak: passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
