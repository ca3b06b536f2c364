#!/usr/bin/env python3
"""Peak memory per cell of each solver: the figures behind granflow check's memory estimate
(src/granflow/sim/case_check.cpp, bytesPerCell).

    bench/memory_per_cell.py [--granflow build/granflow] [--cells 40000,160000] [SOLVER ...]

For each solver a shipped case is scaled to two cell counts (the same aspect ratio), run for
three steps without frames or checkpoints, and its peak resident size read from
/usr/bin/time; the slope between the two sizes is the memory per cell, the intercept the fixed
part of a process. Prints one line per solver and the estimate granflow check would give.
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASES = {
    'advection': 'tests/data/cases/vortex_small.yaml',
    'two_phase': 'tests/data/cases/hydrostatic.yaml',
    'granular': 'cases/lagree_column_a626.yaml',
    'coupled_mixture': 'tests/data/cases/saturated_small.yaml',
    'richards': 'cases/urea_drainage_richards.yaml',
    'granular_3d': 'cases/mangeney_slope0_mui_3d.yaml',
}


def scaled(case, target):
    """The case with about `target` cells, three steps long, writing nothing but monitors."""
    base = case['grid']['cells']
    total = 1
    for n in base:
        total *= n
    axes = sum(1 for n in base if n > 1)
    factor = (target / total) ** (1.0 / axes)
    case = dict(case)
    case['grid'] = dict(case['grid'], cells=[max(2, round(n * factor)) if n > 1 else 1 for n in base])
    time = dict(case['time'])
    time['end'] = min(time['end'], 3 * time.get('max_dt', time['end']))
    case['time'] = time
    case['output'] = dict(case.get('output', {}), field_interval=0, profile_times=[],
                          checkpoint_interval=0)
    cells = 1
    for n in case['grid']['cells']:
        cells *= n
    return case, cells


def peak_bytes(granflow, case, case_dir, folder):
    # Beside the original, so that the files it names (time series) resolve as they do for it.
    with tempfile.NamedTemporaryFile('w', suffix='.yaml', dir=case_dir, delete=False) as out:
        yaml.safe_dump(case, out)
        path = out.name
    try:
        run = subprocess.run(['/usr/bin/time', '-v', granflow, 'run', path, '--output',
                              os.path.join(folder, 'run')], capture_output=True, text=True)
    finally:
        os.remove(path)
    found = re.search(r'Maximum resident set size \(kbytes\): (\d+)', run.stderr)
    if run.returncode != 0 or not found:
        sys.exit(f'memory_per_cell: the run of {path} failed:\n{run.stderr[-2000:]}')
    return int(found.group(1)) * 1024


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--granflow', default=os.path.join(ROOT, 'build', 'granflow'))
    parser.add_argument('--cells', default='40000,160000')
    parser.add_argument('solvers', nargs='*', default=list(CASES))
    args = parser.parse_args()
    small, large = (int(n) for n in args.cells.split(','))
    for solver in args.solvers:
        case_path = os.path.join(ROOT, CASES[solver])
        with open(case_path) as text:
            case = yaml.safe_load(text)
        results = []
        for target in (small, large):
            variant, cells = scaled(case, target)
            with tempfile.TemporaryDirectory() as folder:
                results.append((cells, peak_bytes(args.granflow, variant,
                                                  os.path.dirname(case_path), folder)))
        (n1, m1), (n2, m2) = results
        per_cell = (m2 - m1) / (n2 - n1)
        print(f'{solver}: {n1} cells {m1 / 2**20:.1f} MiB, {n2} cells {m2 / 2**20:.1f} MiB: '
              f'{per_cell:.0f} bytes per cell, {(m1 - per_cell * n1) / 2**20:.1f} MiB fixed',
              flush=True)


if __name__ == '__main__':
    main()
