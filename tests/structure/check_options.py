#!/usr/bin/env python3
"""Options test (issue 24): every PETSc option granflow reads itself appears in -help.

Finds every option name the code in src/ reads (PetscOptionsInt/Real/Bool/... declarations in a
PetscOptionsBegin block, and any ad-hoc PetscOptionsGet* left), runs `granflow run CASE -help`
on a copy of CASE cut to a few steps, and fails naming each option the help does not list (with
any prefix: -ns_pc_smg_smooths, -water_ns_pc_smg_smooths, ...) and with its default
("<now 2 : formerly 2>", "<2. : 2.>", ": <TRUE : TRUE>", as PETSc prints them).
Usage: check_options.py GRANFLOW SOURCE_DIR CASE
"""
import pathlib
import re
import subprocess
import sys
import tempfile

TYPES = r"(?:Int|Real|Scalar|Bool|String|Enum|EList|FList|IntArray|RealArray|ScalarArray|" \
        r"BoolArray|StringArray|EnumArray|BoundedInt|RangeInt|BoundedReal|RangeReal)"
# A declaration or read of an option: the first string literal of the call is its name.
CALL = re.compile(r"PetscOptions(?:Get)?" + TYPES + r"(?:_Private)?\s*\([^\"]*?\"-([A-Za-z0-9_]+)\"",
                  re.S)


def options_in_source(root):
    names = {}
    for path in sorted((root / "src").rglob("*.[ch]pp")):
        text = path.read_text(encoding="utf-8")
        for match in CALL.finditer(text):
            line = text.count("\n", 0, match.start()) + 1
            names.setdefault(match.group(1), f"{path.relative_to(root)}:{line}")
    return names


def main():
    granflow, root, case = sys.argv[1], pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3])
    names = options_in_source(root)
    if len(names) < 5:
        print(f"only {len(names)} options found in {root}/src: the pattern no longer matches")
        return 1
    with tempfile.TemporaryDirectory() as tmp:
        # A few steps are enough: the solvers read their options when they are built.
        text = case.read_text(encoding="utf-8")
        text, count = re.subn(r"(?m)^(\s*end:\s*)[0-9.eE+-]+", r"\g<1>0.02", text, count=1)
        if count != 1:
            print(f"{case}: no time.end to shorten")
            return 1
        short = pathlib.Path(tmp) / case.name
        short.write_text(text, encoding="utf-8")
        run = subprocess.run([granflow, "run", str(short), "--output", str(pathlib.Path(tmp) / "run"),
                              "-help"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                             text=True, timeout=120, check=False)
    output = run.stdout
    missing = []
    for name, where in sorted(names.items()):
        listed = re.search(r"(?m)^\s*-(?:[A-Za-z0-9]+_)*?" + re.escape(name) + r":? <[^>]*>",
                           output)
        if not listed:
            missing.append(f"-{name} (read at {where}) is not listed by -help with its default")
    for line in missing:
        print(line)
    print(f"{len(names)} options read by src/, {len(missing)} missing from "
          f"`granflow run {case.name} -help` (exit {run.returncode})")
    if missing:
        print("--- -help output (last 40 lines) ---")
        print("\n".join(output.splitlines()[-40:]))
    return 1 if missing or run.returncode != 0 else 0


if __name__ == "__main__":
    sys.exit(main())
