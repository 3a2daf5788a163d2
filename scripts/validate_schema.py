#!/usr/bin/env python3
"""Validates rigflow files against the JSON Schemas in docs/schema/ with a real validator
(python3-jsonschema), as an editor would.

  validate_schema.py FILE...   validates the files given; the kind comes from the version key
                               (rigflow_rig: rig file, rigflow_sweep: sweep file, else diagram)
  validate_schema.py --expect-invalid FILE...
                               succeeds only if every file given is invalid
  validate_schema.py           the repository check (ctest `schema_validates_repository`):
                               every diagram, rig and sweep file in diagrams/, tests/ and bench/
                               is valid, and every file of MUST_BE_INVALID is invalid

Exit status: 0 when every check holds, 1 otherwise.
"""
import argparse
import json
import pathlib
import re
import sys

import jsonschema
import yaml

ROOT = pathlib.Path(__file__).resolve().parent.parent

# Folders whose files are wrong on purpose. Unit mistakes are not schema-level errors: those
# files may be valid or not.
# examples/custom_block uses a block type of its own, which the schema of rigflow's registry lacks.
NOT_CHECKED = ["tests/diagrams/malformed", "tests/diagrams/unit_mistakes", "examples/custom_block"]

# The malformed catalogue (tests/diagrams/malformed_test.cc) that is wrong at the schema level:
# a file rigflow refuses for its keys, their types or their form, which the schema must refuse too.
# (The others are wrong in ways only the loader can see: YAML syntax, duplicate keys, unknown
# units, wiring, widths, values out of range.)
MUST_BE_INVALID = {
    "missing_version.yaml": "no 'rigflow: 1' (a required key)",
    "wrong_version.yaml": "'rigflow: 2' (the version is 1)",
    "unknown_top_level_key.yaml": "unknown key 'wries' at the top",
    "no_blocks_section.yaml": "no 'blocks' (a required key)",
    "unknown_block_type.yaml": "unknown block type 'integrater'",
    "unknown_block_parameter.yaml": "unknown key 'kk' for a gain",
    "missing_required_parameter.yaml": "a gain without 'k' (a required parameter)",
    "block_without_type.yaml": "a block without 'type'",
    "invalid_block_name.yaml": "block name 'input-signal' (letters, digits and '_')",
    "wire_without_arrow.yaml": "wire 'u.out => y.in' has no '->'",
    "wire_with_two_arrows.yaml": "wire with two '->'",
    "wire_bad_endpoint.yaml": "wire endpoint 'u.out[one]' (an index is digits)",
    "wire_without_port.yaml": "wire endpoint 'u' without a port, outside a subsystem",
    "log_without_port.yaml": "log entry 'u' without a port",
    "bad_solver_method.yaml": "solver method 'rk45' (bdf, adams, rk4, euler)",
    "unknown_simulation_key.yaml": "unknown key 't_stop' in simulation",
    "subsystem_without_ports.yaml": "an inline subsystem without 'ports'",
}


class Loader(yaml.SafeLoader):
    """YAML as rigflow (yaml-cpp) and the YAML language server read it: yes/no/on/off and
    dates stay text; only true and false are booleans."""


Loader.yaml_implicit_resolvers = {
    first: [(tag, regexp) for tag, regexp in resolvers if tag not in ("tag:yaml.org,2002:bool", "tag:yaml.org,2002:timestamp")]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
for first in "tTfF":
    Loader.yaml_implicit_resolvers.setdefault(first, []).append(
        ("tag:yaml.org,2002:bool", re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$")))


def kind_of(document):
    if isinstance(document, dict) and "rigflow_rig" in document:
        return "rig"
    if isinstance(document, dict) and "rigflow_sweep" in document:
        return "sweep"
    return "diagram"


def validators(schema_dir):
    out = {}
    for kind in ("diagram", "rig", "sweep"):
        schema = json.loads((schema_dir / f"{kind}.schema.json").read_text())
        jsonschema.Draft7Validator.check_schema(schema)  # the schema itself is well formed
        out[kind] = jsonschema.Draft7Validator(schema)
    return out


def errors_of(path, checkers):
    """(kind, [messages]) for one file."""
    try:
        document = yaml.load(path.read_text(encoding="utf-8"), Loader=Loader)
    except yaml.YAMLError as error:  # not a schema matter, but never valid
        return "diagram", [f"not YAML: {error}".replace("\n", " ")]
    kind = kind_of(document)
    messages = []
    for error in sorted(checkers[kind].iter_errors(document), key=lambda e: list(e.absolute_path)):
        where = "/".join(str(p) for p in error.absolute_path) or "(top)"
        messages.append(f"{where}: {error.message[:300]}")
    return kind, messages


def repository_files():
    files = []
    for folder in ("diagrams", "tests", "bench", "examples"):
        for path in sorted((ROOT / folder).rglob("*.y*ml")):
            relative = path.relative_to(ROOT).as_posix()
            if not any(relative.startswith(skip + "/") for skip in NOT_CHECKED):
                files.append(path)
    return files


def check_repository(checkers):
    failures = []
    counts = {"diagram": 0, "rig": 0, "sweep": 0}
    for path in repository_files():
        kind, messages = errors_of(path, checkers)
        counts[kind] += 1
        for message in messages:
            failures.append(f"{path.relative_to(ROOT)} ({kind}) should be valid: {message}")
    # Enough files of each kind, so that the check cannot pass by finding none.
    for kind, least in (("diagram", 20), ("rig", 7), ("sweep", 5)):
        if counts[kind] < least:
            failures.append(f"only {counts[kind]} {kind} files found (expected at least {least})")
    if not MUST_BE_INVALID:
        failures.append("MUST_BE_INVALID is empty")
    malformed = ROOT / "tests/diagrams/malformed"
    for name, reason in MUST_BE_INVALID.items():
        path = malformed / name
        if not path.is_file():
            failures.append(f"{path.relative_to(ROOT)} is listed in MUST_BE_INVALID but does not exist")
            continue
        kind, messages = errors_of(path, checkers)
        if kind != "diagram" or not messages:
            failures.append(f"{path.relative_to(ROOT)} should be invalid ({reason}), but the {kind} schema accepts it")
    print(f"validate_schema: checked {counts['diagram']} diagrams, {counts['rig']} rig files, {counts['sweep']} sweep files "
          f"and {len(MUST_BE_INVALID)} malformed files (jsonschema {jsonschema_version()})")
    return failures


def jsonschema_version():
    try:
        from importlib.metadata import version
        return version("jsonschema")
    except Exception:  # an older Python, or a distribution without metadata
        return "?"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("files", nargs="*", type=pathlib.Path, help="files to validate (default: the repository check)")
    parser.add_argument("--expect-invalid", action="store_true", help="succeed only if every file is invalid")
    parser.add_argument("--schemas", type=pathlib.Path, default=ROOT / "docs/schema", help="folder of the *.schema.json")
    args = parser.parse_args()
    checkers = validators(args.schemas)
    if args.files:
        failures = []
        for path in args.files:
            kind, messages = errors_of(path, checkers)
            print(f"{path}: {'invalid' if messages else 'valid'} {kind} file")
            for message in messages:
                print(f"  {message}")
            if args.expect_invalid and not messages:
                failures.append(f"{path} should be invalid, but the {kind} schema accepts it")
            if not args.expect_invalid and messages:
                failures.append(f"{path} is not a valid {kind} file")
    else:
        failures = check_repository(checkers)
    for failure in failures:
        print("error: " + failure, file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
