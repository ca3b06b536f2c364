#!/usr/bin/env python3
"""Layer test (issue 24): every #include "granflow/..." in src/ (and app/) points down or sideways.

The layers, bottom to top (docs/architecture.md, "Layers", lists the same order):
  util     errors, text, signals, PETSc option helpers (and the generated version.hpp)
  grid     Grid, Field, FieldView, ghost exchange: the bottom of the core
  core     FieldSet, StagePipeline, regions, diagnostics, boundary kinds, Vec3
  physics  pure functions of local state
  numerics kernels on FieldViews
  linear   PETSc linear solvers: pressure and viscous operators, their preconditioners
  case     the case file -> CaseConfig
  io       writers and readers: VTK, checkpoints, run folder, profiles
  solvers  the flow solvers
  sim      the driver: time, outputs, checkpoints
  app      the program (app/)
A file may include its own layer and any layer below it; an include of a higher layer fails,
named file:line. Usage: check_layers.py SOURCE_DIR
"""
import pathlib
import re
import sys

LAYERS = ["util", "grid", "core", "physics", "numerics", "linear", "case", "io", "solvers", "sim",
          "app"]
RANK = {name: i for i, name in enumerate(LAYERS)}
INCLUDE = re.compile(r'^\s*#\s*include\s*"granflow/([^"]+)"')


def layer_of(path_in_granflow):
    """The layer of a path below granflow/ ("core/field_set.hpp" -> core)."""
    parts = path_in_granflow.split("/")
    if len(parts) == 1:  # granflow/version.hpp: generated, util-like
        return "util"
    return parts[0]


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
    sources = sorted((root / "src" / "granflow").rglob("*.[ch]pp"))
    sources += sorted((root / "app").rglob("*.[ch]pp"))
    if not sources:
        print(f"no sources under {root}/src/granflow", file=sys.stderr)
        return 2
    failures, checked = [], 0
    for path in sources:
        rel = path.relative_to(root)
        if rel.parts[0] == "app":
            own = "app"
        else:
            own = layer_of("/".join(rel.parts[2:]))
        if own not in RANK:
            failures.append(f"{rel}: folder '{own}' is in no layer (add it to LAYERS)")
            continue
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            match = INCLUDE.match(line)
            if not match:
                continue
            checked += 1
            target = layer_of(match.group(1))
            if target not in RANK:
                failures.append(f"{rel}:{number}: includes granflow/{match.group(1)}, "
                                f"whose folder '{target}' is in no layer")
            elif RANK[target] > RANK[own]:
                failures.append(f"{rel}:{number}: {own} includes granflow/{match.group(1)} "
                                f"({target} is above {own})")
    for failure in failures:
        print(failure)
    print(f"{checked} includes in {len(sources)} files checked; order: {' -> '.join(LAYERS)}; "
          f"{len(failures)} pointing up")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
