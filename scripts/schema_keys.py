#!/usr/bin/env python3
"""Checks that the JSON Schemas in docs/schema/ allow exactly the keys rigflow's readers allow,
wherever a reader refuses unknown keys (ctest `schema_keys_match_readers`).

  schema_keys.py RIGFLOW     RIGFLOW: the built `rigflow` binary

For each place, a small file with an unknown key is given to rigflow, which refuses it with
"unknown key 'zzz_unknown' in WHAT (expected one of: a, b, ...)"; that list must equal the
schema's properties at that place. The rig and sweep schemas are written by hand
(framework/cli/file_schemas.cc), so this is what keeps them honest; the diagram's keys outside
the blocks are checked the same way. Exit status: 0 when every place agrees, 1 otherwise.
"""
import json
import pathlib
import re
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent
KEY = "zzz_unknown"
LAG = (ROOT / "diagrams/first_order_lag.yaml").as_posix()
PLANT = (ROOT / "diagrams/rigs/tlip_plant.yaml").as_posix()
RIG = "rigflow_rig: 1\ntransport: {type: udp, port: 1}\n"
SWEEP = f"rigflow_sweep: 1\ndiagram: {LAG}\nvariables: {{a: {{list: [1]}}}}\n"

# (what, kind, file text, files beside it, the schema's properties there)
PLACES = [
    ("diagram", "diagram", f"rigflow: 1\n{KEY}: 1\nblocks: {{u: {{type: step}}}}\n", {},
     lambda d: set(d["properties"]) - {"ports"}),  # ports: a subsystem file's
    ("simulation", "diagram", f"rigflow: 1\nblocks: {{u: {{type: step}}}}\nsimulation: {{{KEY}: 1}}\n", {},
     lambda d: set(d["properties"]["simulation"]["properties"])),
    ("solver", "diagram", f"rigflow: 1\nblocks: {{u: {{type: step}}}}\nsimulation: {{solver: {{{KEY}: 1}}}}\n", {},
     lambda d: set(d["properties"]["simulation"]["properties"]["solver"]["properties"])),
    ("subsystem block", "diagram", f"rigflow: 1\nblocks: {{s: {{type: subsystem, {KEY}: 1}}}}\n", {},
     lambda d: set(next(b for b in d["definitions"]["block"]["allOf"]
                        if b["if"]["properties"]["type"]["const"] == "subsystem")["then"]["properties"])),
    ("subsystem ports", "diagram",
     f"rigflow: 1\nblocks: {{s: {{type: subsystem, ports: {{{KEY}: 1}}, blocks: {{u: {{type: step}}}}}}}}\n", {},
     lambda d: set(d["definitions"]["ports"]["properties"])),
    ("subsystem file", "diagram", "rigflow: 1\nblocks: {s: {type: subsystem, file: part.yaml}}\n",
     {"part.yaml": f"{KEY}: 1\nports: {{inputs: [], outputs: []}}\nblocks: {{u: {{type: step}}}}\n"},
     lambda d: set(d["properties"]) - {"log", "simulation"}),  # a subsystem file has no run
    ("rig file", "rig", RIG + f"{KEY}: 1\n", {}, lambda r: set(r["properties"])),
    ("transport", "rig", f"rigflow_rig: 1\ntransport: {{type: udp, port: 1, {KEY}: 1}}\n", {},
     lambda r: set(r["definitions"]["transport"]["properties"])),
    ("sensor", "rig", RIG + f"sensors: [{{channel: 0, port: plant.x, {KEY}: 1}}]\n", {},
     lambda r: set(r["definitions"]["sensor"]["properties"])),
    ("actuator", "rig", RIG + f"actuators: [{{channel: 0, port: plant.V, {KEY}: 1}}]\n", {},
     lambda r: set(r["definitions"]["actuator"]["properties"])),
    ("sweep file", "sweep", f"rigflow_sweep: 1\n{KEY}: 1\n", {}, lambda s: set(s["properties"])),
]
for variable in ("grid", "uniform", "normal"):
    PLACES.append((f"{variable} variable", "sweep",
                   f"rigflow_sweep: 1\ndiagram: {LAG}\nvariables: {{a: {{{variable}: {{{KEY}: 1}}}}}}\n", {},
                   lambda s, v=variable: set(s["definitions"]["variable"]["properties"][v]["properties"])))
for metric in ("final", "settled"):
    PLACES.append((f"{metric} metric", "sweep", SWEEP + f"metrics: {{m: {{{metric}: u.out, {KEY}: 1}}}}\n", {},
                   lambda s, m=metric: set(next(k for k in s["definitions"]["metric"]["oneOf"]
                                                if k["required"][0] == m)["properties"])))

LISTED = re.compile(rf"unknown key '{KEY}' in [^(]*\(expected one of: ([^)]*)\)")
# Where a metric has no kind, the reader names them all instead.
METRIC_KINDS = re.compile(r"needs one of ([a-z_, ]+)")


def command(kind, path):
    if kind == "rig":
        return ["rig-emulator", "--rig", path, "--plant", PLANT, "--duration", "0"]
    return ["sweep" if kind == "sweep" else "check", path]


def refusal(rigflow, kind, text, beside):
    with tempfile.TemporaryDirectory() as folder:
        for name, content in beside.items():
            pathlib.Path(folder, name).write_text(content)
        path = pathlib.Path(folder, "probe.yaml")
        path.write_text(text)
        run = subprocess.run([rigflow] + command(kind, str(path)), capture_output=True, text=True, timeout=60)
    return run.returncode, run.stderr


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    rigflow = sys.argv[1]
    schemas = {k: json.loads((ROOT / f"docs/schema/{k}.schema.json").read_text()) for k in ("diagram", "rig", "sweep")}
    failures = []
    for what, kind, text, beside, in_schema in PLACES:
        status, error = refusal(rigflow, kind, text, beside)
        match = LISTED.search(error)
        if status != 1 or not match:
            failures.append(f"{what}: rigflow did not refuse '{KEY}' with the list of keys (exit {status}): {error.strip()}")
            continue
        reader = {key.strip() for key in match.group(1).split(",")}
        schema = in_schema(schemas[kind])
        if reader != schema:
            failures.append(f"{what}: only rigflow allows {sorted(reader - schema)}, only the schema {sorted(schema - reader)}")
    # The metric kinds: each is one branch of the schema's oneOf.
    status, error = refusal(rigflow, "sweep", SWEEP + f"metrics: {{m: {{{KEY}: 1}}}}\n", {})
    match = METRIC_KINDS.search(error)
    kinds = {k["required"][0] for k in schemas["sweep"]["definitions"]["metric"]["oneOf"]}
    if not match or {k.strip() for k in match.group(1).replace(" and ", ", ").split(",")} != kinds:
        failures.append(f"metric kinds: the schema has {sorted(kinds)}; rigflow said: {error.strip()}")
    for failure in failures:
        print("error: " + failure, file=sys.stderr)
    print(f"schema_keys: {len(PLACES) + 1} places checked, {len(failures)} disagree")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
