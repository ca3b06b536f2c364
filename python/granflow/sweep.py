"""Parameter sweeps: one `granflow run` per variant, several at once, resumable.

    table = granflow.sweep("cases/mangeney_slope0_mui.yaml",
                           {"materials.beads.mu_s": [0.38, 0.43, 0.48]}, jobs=2)
    table[["mu_s", "status", "final_front"]]

Each variant is the base case with `--set KEY=VALUE` overrides on granflow's command line; its
run folder is `<sweep folder>/<variant name>`, its output (stdout and stderr) goes to
`<sweep folder>/<variant name>.log` and granflow writes its own run.log in the run folder.
"""

import concurrent.futures
import datetime
import itertools
import os
import re
import shutil
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import yaml

from ._executable import granflow_executable
from .results import read_run
from .yaml_values import to_yaml as format_value  # the --set text of a value

__all__ = ["sweep", "format_value"]

_RESUMABLE = "completed"


def _labels(keys):
    """Short labels of dotted keys for folder names: the last component, or the full key where
    two keys share their last component."""
    last = [k.rsplit(".", 1)[-1] for k in keys]
    return [last[i] if last.count(last[i]) == 1 else k for i, k in enumerate(keys)]


def _safe_name(text):
    """A file-system-safe folder name: letters, digits and . _ - = , + kept, others become _."""
    name = re.sub(r"[^A-Za-z0-9._=,+-]", "_", text).strip(".") or "variant"
    return name[:200]


def _variant_names(keys, combinations):
    """Readable, unique folder names, e.g. "mu_s=0.4,I0=0.3", in the order of `combinations`.
    A key with one value (the same in every variant) is left out of the names unless no key
    has several."""
    varying = [a for a in range(len(keys)) if len({format_value(c[a]) for c in combinations}) > 1]
    shown = varying or list(range(len(keys)))
    labels = _labels([keys[a] for a in shown])
    names, used = [], set()
    for values in combinations:
        base = _safe_name(",".join(f"{l}={format_value(values[a])}"
                                   for l, a in zip(labels, shown)))
        name, n = base, 2
        while name in used:  # two values that sanitise alike, e.g. "a/b" and "a:b"
            name, n = f"{base}_{n}", n + 1
        used.add(name)
        names.append(name)
    return names


def _case_name(text, fallback):
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError:
        data = None
    name = data.get("name") if isinstance(data, dict) else None
    return str(name) if name else fallback


def _last_error_line(text):
    """The last line of a log that reports an error, else its last warning (granflow's "stopped
    by signal ..." of an interrupted run), else its last non-empty line."""
    lines = [line.strip() for line in text.splitlines() if line.strip()]
    for word in ("error", "warning"):
        for line in reversed(lines):
            if word in line.lower():
                return line
    return lines[-1] if lines else ""


def _prepare_base(case):
    """(absolute path of the base case file or None, its case name, the overrides every
    variant starts with). A Case loaded from a file runs that file with the Case's own
    overrides first (so relative paths in the case still resolve from its folder); a Case made
    from text has no file and is saved as <folder>/base.yaml by the caller."""
    if isinstance(case, (str, os.PathLike)):
        path = os.path.abspath(os.fspath(case))
        if not os.path.isfile(path):
            raise FileNotFoundError(f"sweep: {path}: no such case file")
        with open(path, encoding="utf-8") as f:
            text = f.read()
        stem = os.path.splitext(os.path.basename(path))[0]
        return path, _case_name(text, stem), []
    if not (hasattr(case, "text") and hasattr(case, "save")):
        raise TypeError("sweep: case must be a path or a granflow.Case (with .text and .save)")
    source = getattr(case, "path", None)
    fallback = os.path.splitext(os.path.basename(source))[0] if source else "case"
    if source and os.path.isfile(source):
        return (os.path.abspath(source), _case_name(case.text, fallback),
                list(getattr(case, "overrides", [])))
    return None, _case_name(case.text, fallback), []


def _save_case(case, folder):
    path = os.path.join(folder, "base.yaml")
    fresh = os.path.join(folder, ".base.yaml.new")
    if os.path.exists(fresh):
        os.remove(fresh)  # our own temporary file, left by a sweep that was stopped here
    case.save(fresh)
    with open(fresh, encoding="utf-8") as f:
        text = f.read()
    if os.path.exists(path):
        with open(path, encoding="utf-8") as f:
            old = f.read()
        os.remove(fresh)
        if old != text:
            raise ValueError(f"sweep: {path} holds another base case than this one; its runs "
                             "came from it. Use another folder, or move that one away")
    else:
        os.replace(fresh, path)
    return path


def _environment(ranks):
    env = dict(os.environ)
    if ranks > 1 and hasattr(os, "geteuid") and os.geteuid() == 0:
        # Open MPI refuses to run as root without these (containers, CI).
        env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
        env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    return env


def _extra_overrides(extra_args):
    """The KEY=VALUE of every `--set KEY=VALUE` in extra_args, in order."""
    args = list(extra_args)
    return [args[i + 1] for i in range(len(args) - 1) if args[i] == "--set"]


def _reusable(run_folder, overrides, base_path):
    """True when `run_folder` holds a completed run of the base case with exactly `overrides`."""
    manifest_path = os.path.join(run_folder, "manifest.yaml")
    if not os.path.isfile(manifest_path):
        return False
    try:
        with open(manifest_path, encoding="utf-8") as f:
            manifest = yaml.safe_load(f) or {}
    except (OSError, yaml.YAMLError):
        return False
    recorded = [str(o) for o in (manifest.get("overrides") or [])]
    case_file = manifest.get("case_file")
    same_case = case_file is None or os.path.abspath(str(case_file)) == base_path
    return manifest.get("status") == _RESUMABLE and recorded == overrides and same_case


class _Progress:
    """The progress line on stderr: rewritten in place on a terminal, one line per change
    otherwise."""

    def __init__(self, total, enabled):
        self.total, self.enabled = total, enabled
        self.done = self.running = self.failed = 0
        self.lock = threading.Lock()
        self.tty = enabled and sys.stderr.isatty()

    def update(self, started=0, finished=0, failed=0):
        with self.lock:
            self.running += started - finished
            self.done += finished
            self.failed += failed
            if self.enabled:
                line = (f"sweep: {self.done}/{self.total} done, {self.running} running, "
                        f"{self.failed} failed")
                sys.stderr.write(("\r" + line) if self.tty else (line + "\n"))
                sys.stderr.flush()

    def close(self):
        if self.tty:
            sys.stderr.write("\n")


class _SweepLog:
    def __init__(self, path):
        self.path, self.lock = path, threading.Lock()

    def write(self, message):
        stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
        with self.lock, open(self.path, "a", encoding="utf-8") as f:
            f.write(f"{stamp} {message}\n")


def _check_variants(executable, base, variants, extra_args, jobs):
    """Runs `granflow check BASE --set ...` for every variant; raises ValueError with the first
    refused variant's message (granflow's own, naming the key and value) before anything runs."""
    def check(variant):
        name, overrides = variant
        command = [executable, "check", base] + _set_args(overrides) + list(extra_args)
        done = subprocess.run(command, capture_output=True, text=True)
        return name, command, done

    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        for name, command, done in pool.map(check, variants):
            if done.returncode != 0:
                message = _last_error_line(done.stderr + "\n" + done.stdout)
                raise ValueError(f"sweep: variant {name}: granflow check refused it "
                                 f"(exit {done.returncode}): {message}")


def _status_of(returncode, run_folder):
    """A finished run's status from granflow's exit code (README, "Exit codes"): the manifest
    alone could be an older run's, where granflow refused to start (exit 2)."""
    if returncode == 0:
        manifest = os.path.join(run_folder, "manifest.yaml")
        if os.path.isfile(manifest) and read_run(run_folder).status == "completed":
            return "completed"
        return "failed"
    if returncode == 3:
        return "diverged"
    if returncode >= 128 or returncode < 0:  # 128 + signal; Popen gives -signal when killed
        return "interrupted"
    return "failed"


def _set_args(overrides):
    return [a for override in overrides for a in ("--set", override)]


def sweep(case, parameters, ranks=1, jobs=2, folder=None, progress=True, extra_args=()):
    """Runs the base `case` once per combination of `parameters` and tabulates the results.

    Args:
        case: a case file's path, or a `granflow.Case` (saved as <folder>/base.yaml, which the
            runs then use: relative paths inside the case resolve from the sweep folder, so a
            Case reading data files by relative path is better saved beside them and passed
            as a path).
        parameters: {dotted key: [values]}, e.g. {"materials.beads.mu_s": [0.38, 0.48]}. The
            variants are the Cartesian product in the dict's order, the last key varying
            fastest. Values are written as YAML by `format_value`.
        ranks: MPI ranks per run (`mpirun -np ranks`, when more than 1).
        jobs: how many runs at once.
        folder: the sweep folder (default runs/<case name>_sweep); each variant runs in
            <folder>/<name>, name like "mu_s=0.38" (the key's last component; the full key
            where two keys share it), joined by "," for several keys; keys with a single
            value are left out of the name (unless every key has one).
        progress: print "sweep: 2/3 done, 1 running, 0 failed" on stderr.
        extra_args: more arguments for every `granflow run` (and check), e.g. PETSc options
            or a `--set KEY=VALUE` common to all variants.

    Every variant to run is first validated with `granflow check BASE --set KEY=VALUE ...`; a
    refused one raises ValueError with granflow's message, and nothing runs.

    Resuming: a variant whose folder holds a completed run (manifest status "completed") of the
    same base case file and the same overrides (the manifest's `overrides`) is not run again
    (status "reused"). Any other run there (failed, diverged, interrupted) is run again from
    the start with `--force`, which empties only a granflow run folder.

    Returns a pandas DataFrame, one row per variant in the variants' order: the parameter keys
    (the values given), "variant" (folder name), "folder" (absolute path), "status"
    ("completed", "reused", or from granflow's exit code "failed" (1, 2), "diverged" (3),
    "interrupted" (128 + signal)),
    "returncode" (of granflow; None when reused), "wall_time_s" (the manifest's, the time loop
    of granflow; NaN without one), "elapsed_s" (the subprocess's wall clock in this sweep, 0 when
    reused), "error" (the last error line of the variant's log, "" when it completed) and
    "final_<column>" for every column of the last row of the run's monitors.csv (final_time,
    final_step, final_front, ...). The table is also written to <folder>/sweep.csv; the runs'
    starts and ends are appended to <folder>/sweep.log.
    """
    if not isinstance(parameters, dict) or not parameters:
        raise ValueError("sweep: parameters must be a non-empty dict {key: [values]}")
    keys = list(parameters)
    for key in keys:
        values = parameters[key]
        if not isinstance(key, str) or not key:
            raise ValueError(f"sweep: parameter key {key!r} is not a dotted case key")
        if isinstance(values, (str, bytes)) or not hasattr(values, "__iter__"):
            raise ValueError(f"sweep: parameters[{key!r}] must be a list of values, "
                             f"got {values!r}")
        if len(list(values)) == 0:
            raise ValueError(f"sweep: parameters[{key!r}] is empty")
    if int(ranks) < 1 or int(jobs) < 1:
        raise ValueError(f"sweep: ranks ({ranks}) and jobs ({jobs}) must be at least 1")
    ranks, jobs = int(ranks), int(jobs)

    executable = granflow_executable()
    base_path, name, base_overrides = _prepare_base(case)
    folder = os.path.abspath(folder if folder is not None
                             else os.path.join("runs", _safe_name(name) + "_sweep"))
    new_folder = not os.path.exists(folder)
    os.makedirs(folder, exist_ok=True)
    saved_base = None
    if base_path is None:
        base_path = saved_base = _save_case(case, folder)
    launcher = []
    if ranks > 1:
        mpirun = shutil.which("mpirun")
        if not mpirun:
            raise FileNotFoundError("sweep: ranks > 1 needs mpirun, which is not on PATH")
        launcher = [mpirun, "-np", str(ranks)]

    combinations = list(itertools.product(*(list(parameters[k]) for k in keys)))
    names = _variant_names(keys, combinations)
    overrides = [base_overrides + [f"{k}={format_value(v)}" for k, v in zip(keys, values)]
                 for values in combinations]
    recorded = [o + _extra_overrides(extra_args) for o in overrides]  # as granflow records them
    # Runs that will be reused passed the check when they ran; check the others.
    to_check = [(names[i], overrides[i]) for i in range(len(names))
                if not _reusable(os.path.join(folder, names[i]), recorded[i], base_path)]
    try:
        _check_variants(executable, base_path, to_check, extra_args, jobs)
    except ValueError:
        if new_folder:  # leave no trace of a sweep that never started
            if saved_base:
                os.remove(saved_base)
            os.rmdir(folder)
        raise

    log = _SweepLog(os.path.join(folder, "sweep.log"))
    log.write(f"sweep of {base_path}: {len(names)} variants, ranks {ranks}, jobs {jobs}, "
              f"granflow {executable}")
    bar = _Progress(len(names), progress)
    stop = threading.Event()  # set on Ctrl-C: no new runs start
    running, running_lock = set(), threading.Lock()

    def run_variant(index):
        run_folder = os.path.join(folder, names[index])
        row = {"variant": names[index], "folder": run_folder, "returncode": None,
               "elapsed_s": 0.0, "error": ""}
        # granflow records the overrides in command-line order: the variant's, then extra_args'.
        if _reusable(run_folder, recorded[index], base_path):
            log.write(f"{names[index]}: reused ({run_folder})")
            bar.update(finished=1)
            row["status"] = "reused"
            return row
        if stop.is_set():
            row.update(status="not run", error="the sweep was interrupted before this run")
            return row
        command = launcher + [executable, "run", base_path] + _set_args(overrides[index]) + \
            ["--output", run_folder] + (["--force"] if os.path.exists(run_folder) else []) + \
            list(extra_args)
        log.write(f"{names[index]}: start: {' '.join(command)}")
        bar.update(started=1)
        began = time.monotonic()
        with open(run_folder + ".log", "w", encoding="utf-8") as out:
            process = subprocess.Popen(command, stdout=out, stderr=subprocess.STDOUT,
                                       env=_environment(ranks))
            with running_lock:
                running.add(process)
                if stop.is_set():  # Ctrl-C came while this one was starting
                    process.send_signal(signal.SIGUSR2)
            try:
                returncode = process.wait()
            finally:
                with running_lock:
                    running.discard(process)
        row["elapsed_s"] = time.monotonic() - began
        row["returncode"] = returncode
        row["status"] = _status_of(returncode, run_folder)
        if row["status"] != "completed":
            with open(run_folder + ".log", encoding="utf-8", errors="replace") as f:
                row["error"] = _last_error_line(f.read()) or f"exit code {returncode}"
        log.write(f"{names[index]}: {row['status']} (exit {returncode}, "
                  f"{row['elapsed_s']:.1f} s){': ' + row['error'] if row['error'] else ''}")
        bar.update(finished=1, failed=int(row["status"] != "completed"))
        return row

    pool = concurrent.futures.ThreadPoolExecutor(max_workers=jobs)
    futures = [pool.submit(run_variant, i) for i in range(len(names))]
    try:
        rows = [f.result() for f in futures]
    except KeyboardInterrupt:
        # Stop the runs as granflow expects (SIGUSR2: a checkpoint, then exit; mpirun forwards
        # it to every rank), wait for them and start no others.
        with running_lock:
            stop.set()
            for process in running:
                process.send_signal(signal.SIGUSR2)
        pool.shutdown(wait=True, cancel_futures=True)
        bar.close()
        log.write("interrupted")
        raise
    pool.shutdown()
    bar.close()

    import pandas as pd  # imported when used: it takes 0.15 s to load
    table = pd.DataFrame([_table_row(keys, combinations[i], rows[i]) for i in range(len(rows))])
    table.to_csv(os.path.join(folder, "sweep.csv"), index=False)
    counts = table["status"].value_counts().to_dict()
    log.write("done: " + ", ".join(f"{n} {s}" for s, n in counts.items()))
    return table


def _table_row(keys, values, row):
    out = dict(zip(keys, values))
    out.update(variant=row["variant"], folder=row["folder"], status=row["status"],
               returncode=row["returncode"], wall_time_s=np.nan, elapsed_s=row["elapsed_s"],
               error=row["error"])
    if os.path.isfile(os.path.join(row["folder"], "manifest.yaml")):
        run = read_run(row["folder"])
        wall = run.manifest.get("wall_time_s")
        out["wall_time_s"] = float(wall) if wall is not None else np.nan
        try:
            monitors = run.monitors
        except FileNotFoundError:
            monitors = None
        if monitors is not None and len(monitors):
            for column in monitors.columns:  # column by column: an int column stays int
                out[f"final_{column}"] = monitors[column].iloc[-1]
    return out
