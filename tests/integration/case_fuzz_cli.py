#!/usr/bin/env python3
"""Fuzz test of `granflow check` through the real program (issue 19).

Takes the shipped valid cases (cases/*.yaml, tests/data/cases/*.yaml), mutates them at random and
runs `granflow check MUTANT` on each, two at a time. For every mutant it asserts:

  * no crash: the exit code is 0 (accepted) or 2 (refused), never 1, another code or a signal;
  * no hang: it ends within a per-file timeout;
  * a refused mutant prints exactly one line on stderr, `granflow: error: FILE:LINE: KEY: ...`,
    with LINE > 0 and a key, and no line longer than 300 characters.

The seed is GRANFLOW_FUZZ_SEED if set, else the time; it is printed, and each mutant's own random
generator derives from (seed, index), so one failure replays with
  GRANFLOW_FUZZ_SEED=S GRANFLOW_FUZZ_ONLY=INDEX case_fuzz_cli.py GRANFLOW SOURCE_DIR SCRATCH_DIR
Failing mutants are kept in SCRATCH_DIR/failures/. Other settings: GRANFLOW_FUZZ_COUNT (mutants,
default 2000), GRANFLOW_FUZZ_JOBS (parallel checks, default 2), GRANFLOW_FUZZ_BUDGET_S (stop
starting new mutants after this many seconds, default 540, so CTest's 600 s timeout is not hit).

Standard library only.
"""

import concurrent.futures
import itertools
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

PER_FILE_TIMEOUT_S = 20
MAX_LINE = 300
MAX_CELLS = 1_000_000  # mutants with more cells are skipped: `check` builds the grid

# ---------------------------------------------------------------------------------------------
# Mutations: each takes (rng, text) and returns the mutated text (str; bytes are kept as
# surrogate escapes so NUL and invalid UTF-8 survive to the file).

NUMBER = re.compile(r"(?<![\w.])[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?(?![\w.])")
KEY = re.compile(r"^(\s*(?:- )?)([A-Za-z_][\w.-]*)(:)", re.M)
BAD_NUMBERS = ["-1", "0", "-0", "1e300", "1e400", "-1e400", "1e15", "1e16", "2147483648",
               "99999999999999999999", "NaN", ".nan", ".inf", "-.inf", "inf", "abc", "''", "~",
               "0x1F", "1_000", "+1", "1e", "--1", "1.2.3", "true", "[]", "{}", "0.0000001",
               "100000", "3", "1e-320"]
SYNTAX = ["[", "]", "{", "}", ":", ": ", ",", "&a ", "*a", "*b ", "!!binary ", "!!str ", "!!map ",
          "? ", "- ", "|", ">", '"', "'", "#", "%YAML 1.2\n", "---\n", "...\n", "@", "`", "&a [*a]",
          "<<: *a\n", "\t", "\\", "!", "%", "*"]
CONTROL = ["\x00", "\x01", "\x07", "\x08", "\x0b", "\x0c", "\x1b", "\x7f", "\udc80", "\udcff",
           "\ufeff", "\u2028", "\u00e9", "\r"]


def lines_of(text):
    return text.split("\n")


def pick_line(rng, lines):
    return rng.randrange(len(lines)) if lines else 0


def delete_line(rng, text):
    lines = lines_of(text)
    del lines[pick_line(rng, lines)]
    return "\n".join(lines)


def duplicate_line(rng, text):
    lines = lines_of(text)
    i = pick_line(rng, lines)
    lines.insert(i, lines[i])
    return "\n".join(lines)


def swap_lines(rng, text):
    lines = lines_of(text)
    i, j = pick_line(rng, lines), pick_line(rng, lines)
    lines[i], lines[j] = lines[j], lines[i]
    return "\n".join(lines)


def change_number(rng, text):
    matches = list(NUMBER.finditer(text))
    if not matches:
        return text
    m = rng.choice(matches)
    return text[:m.start()] + rng.choice(BAD_NUMBERS) + text[m.end():]


def change_key(rng, text):
    matches = list(KEY.finditer(text))
    if not matches:
        return text
    m = rng.choice(matches)
    key = m.group(2)
    kind = rng.randrange(6)
    if kind == 0:  # typo: drop, double or swap a character
        i = rng.randrange(len(key))
        key = rng.choice([key[:i] + key[i + 1:], key[:i] + key[i] + key[i:],
                          key[:i] + key[i + 1:i + 2] + key[i:i + 1] + key[i + 2:]])
    elif kind == 1:
        key = key * rng.choice([10, 100, 2000]) if rng.random() < 0.7 else "k" * 200_000
    elif kind == 2:
        i = rng.randrange(len(key) + 1)
        key = key[:i] + rng.choice(CONTROL) + key[i:]
    elif kind == 3:
        key = key.upper()
    elif kind == 4:
        key = '"' + key + '"'
    else:
        key = rng.choice(["name", "grid", "time", "cells", "type", "material", "x_min", "fields"])
    return text[:m.start(2)] + key + text[m.end(2):]


def edit_line(rng, text, edit):
    """`text` with one random line replaced by edit(rng, line)."""
    lines = lines_of(text)
    i = pick_line(rng, lines)
    lines[i] = edit(rng, lines[i])
    return "\n".join(lines)


def reindent(rng, line):
    kind = rng.randrange(4)
    if kind == 0:
        return " " * rng.randint(1, 5) + line
    if kind == 1:
        return line.lstrip(" ")
    if kind == 2:
        return "\t" + line
    return line[min(len(line) - len(line.lstrip(" ")), rng.randint(1, 3)):]


def change_indentation(rng, text):
    return edit_line(rng, text, reindent)


def truncate(rng, text):
    return text[:rng.randrange(len(text) + 1)]


def insert_syntax(rng, text):
    i = rng.randrange(len(text) + 1)
    return text[:i] + rng.choice(SYNTAX) + text[i:]


def insert_control(rng, text):
    i = rng.randrange(len(text) + 1)
    return text[:i] + rng.choice(CONTROL) * rng.choice([1, 1, 3]) + text[i:]


def list_map_swapped(rng, line):
    kind = rng.randrange(3)
    if kind == 0:
        return line.replace("[", "{").replace("]", "}")
    if kind == 1:
        return line.replace("{", "[").replace("}", "]")
    # A map entry becomes a list item, or the other way.
    stripped = line.lstrip(" ")
    indent = line[:len(line) - len(stripped)]
    return indent + (stripped[2:] if stripped.startswith("- ") else "- " + stripped)


def swap_list_map(rng, text):
    return edit_line(rng, text, list_map_swapped)


def change_line_ends(rng, text):
    return text.replace("\n", rng.choice(["\r\n", "\r", "\n\r", "\r\r\n"]))


def long_value(rng, text):
    matches = list(re.finditer(r": (\S+)$", text, re.M))
    if not matches:
        return text
    m = rng.choice(matches)
    value = rng.choice(["x", "0", "ab\x01", "'q", "[1, "]) * rng.choice([100, 10_000, 100_000])
    return text[:m.start(1)] + value + text[m.end(1):]


def replace_value(rng, text):
    matches = list(re.finditer(r": (\S.*)$", text, re.M))
    if not matches:
        return text
    m = rng.choice(matches)
    value = rng.choice(["[1, 2]", "[1, 2, 3]", "{a: 1}", "[]", "{}", "~", "''", "null", "yes",
                        "[[0, 0], [1, 0], [1, 1]]", "-", "*a", "&a 1", "!!binary aGk=", "|\n  x",
                        "[1, [2, [3, [4]]]]", "box", "two_phase", "air", "\"\\x00\"", "\"\\n\""])
    return text[:m.start(1)] + value + text[m.end(1):]


MUTATIONS = [delete_line, duplicate_line, swap_lines, change_number, change_number, change_key,
             change_key, change_indentation, truncate, insert_syntax, insert_syntax,
             insert_control, swap_list_map, change_line_ends, long_value, replace_value,
             replace_value]


def mutate(rng, text):
    for _ in range(rng.choice([1, 1, 1, 2, 2, 3])):
        text = rng.choice(MUTATIONS)(rng, text)
    return text


def cell_count(text):
    """Largest product of the numbers on any `cells:` line (a mutant may have several)."""
    largest = 0
    for line in re.findall(r"cells\s*:(.*)", text):
        numbers = re.findall(r"\d+(?:\.\d*)?(?:[eE][-+]?\d+)?", line)
        product = 1.0
        for n in numbers:
            product *= float(n)
        largest = max(largest, product)
    return largest


# ---------------------------------------------------------------------------------------------
# Running and judging one mutant


def judge(path_name, returncode, stderr):
    """The problem with one run, or None if it behaved."""
    if returncode < 0:
        return f"killed by signal {-returncode}"
    if returncode == 0:
        return None
    if returncode != 2:
        return f"exit code {returncode} (expected 0 or 2)"
    # splitlines() also breaks at U+2028, U+0085, form feeds...: what a terminal may show so.
    lines = [line for line in stderr.splitlines() if line.strip()]
    too_long = [line for line in stderr.splitlines() if len(line) > MAX_LINE]
    if too_long:
        return f"a stderr line of {len(too_long[0])} characters (at most {MAX_LINE})"
    if len(lines) != 1:
        return f"{len(lines)} lines on stderr (expected exactly one message line)"
    # A key may hold ':' itself ("z_m:in"): it runs to the first ": ", unless it is quoted
    # (granflow quotes keys with spaces at either end or a ": " inside).
    key = r'(?:"(?:[^"\\]|\\.)*"|[^\s"].*?)'
    pattern = re.compile(r"granflow: error: " + re.escape(path_name) + r":(\d+): " + key + r": \S")
    match = pattern.match(lines[0])
    if not match:
        return "the message is not 'granflow: error: FILE:LINE: KEY: problem'"
    if int(match.group(1)) <= 0:
        return f"line {match.group(1)} (expected > 0)"
    return None


def check_once(granflow, scratch, env, name):
    # Lone Open MPI processes started with ess_singleton_isolated share one session directory
    # name (/tmp/ompi.HOST.UID/jf.0); one that ends removes it under another that starts. Each
    # check gets a session directory of its own.
    session = tempfile.mkdtemp(prefix="gfz")
    try:
        done = subprocess.run([granflow, "check", name], cwd=scratch,
                              env=dict(env, OMPI_MCA_orte_tmpdir_base=session),
                              capture_output=True, timeout=PER_FILE_TIMEOUT_S)
        stderr = done.stderr.decode("utf-8", "backslashreplace")
        return done.returncode, stderr, judge(name, done.returncode, stderr)
    except subprocess.TimeoutExpired as timeout:
        stderr = (timeout.stderr or b"").decode("utf-8", "backslashreplace")
        return None, stderr, f"no result within {PER_FILE_TIMEOUT_S} s (hang?)"
    finally:
        shutil.rmtree(session, ignore_errors=True)


def run_one(granflow, scratch, env, index, text):
    """(index, file name, exit code, stderr, problem or None, whether MPI failed to start)."""
    name = f"m{index:05d}.yaml"
    (scratch / name).write_bytes(text.encode("utf-8", "surrogateescape"))
    returncode, stderr, problem = check_once(granflow, scratch, env, name)
    # Should Open MPI still fail to start a process before granflow reads anything, that says
    # nothing about the case: such a run is repeated once (and reported).
    mpi_flake = returncode == 1 and "before MPI_INIT completed" in stderr
    if mpi_flake:
        (scratch / "failures" / (name + ".mpi_start.stderr")).write_text(stderr)
        returncode, stderr, problem = check_once(granflow, scratch, env, name)
    return index, name, returncode, stderr, problem, mpi_flake


def main():
    if len(sys.argv) != 4:
        sys.exit("usage: case_fuzz_cli.py GRANFLOW SOURCE_DIR SCRATCH_DIR")
    granflow = os.path.abspath(sys.argv[1])
    source = Path(sys.argv[2])
    scratch = Path(sys.argv[3]).resolve()
    seed = int(os.environ.get("GRANFLOW_FUZZ_SEED", time.time_ns() % 2**32))
    count = int(os.environ.get("GRANFLOW_FUZZ_COUNT", 2000))
    jobs = int(os.environ.get("GRANFLOW_FUZZ_JOBS", 2))
    budget = float(os.environ.get("GRANFLOW_FUZZ_BUDGET_S", 540))
    only = os.environ.get("GRANFLOW_FUZZ_ONLY")

    seeds = sorted(source.glob("cases/*.yaml")) + sorted(source.glob("tests/data/cases/*.yaml"))
    if not seeds:
        sys.exit(f"no seed cases under {source}")
    texts = [p.read_text() for p in seeds]
    shutil.rmtree(scratch, ignore_errors=True)
    (scratch / "failures").mkdir(parents=True)
    # Cases name their data files relative to the case file (cases/data/...).
    (scratch / "data").symlink_to((source / "cases" / "data").resolve())

    env = dict(os.environ)
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    # A lone process need not start Open MPI's run-time daemon (0.1 s a check instead of 0.5 s).
    env.setdefault("OMPI_MCA_ess_singleton_isolated", "1")
    env.setdefault("OMPI_MCA_pml", "ob1")
    env.setdefault("OMPI_MCA_btl", "self,vader")

    print(f"case_fuzz_cli: seed {seed} (replay: GRANFLOW_FUZZ_SEED={seed}), {count} mutants of "
          f"{len(seeds)} cases, {jobs} at a time, scratch {scratch}", flush=True)

    def mutants():
        """(index, seed case, text) of the mutants to check: `count` of them, not counting those
        skipped for their size."""
        if only is not None:
            indices = [int(only)]
        else:
            indices = itertools.count()
        wanted = 1 if only is not None else count
        for index in indices:
            rng = random.Random(f"{seed}:{index}")
            seed_index = rng.randrange(len(texts))
            text = mutate(rng, texts[seed_index])
            if cell_count(text) > MAX_CELLS:
                skipped[0] += 1
                continue
            yield index, seed_index, text
            wanted -= 1
            if wanted == 0:
                return

    start = time.monotonic()
    accepted = refused = 0
    skipped = [0]  # counted by mutants()
    failures = []
    stopped_early = 0
    origin = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        pending = set()
        for index, seed_index, text in mutants():
            if time.monotonic() - start > budget:
                stopped_early += 1
                continue
            origin[index] = seeds[seed_index]
            pending.add(pool.submit(run_one, granflow, scratch, env, index, text))
            if len(pending) >= 4 * jobs:
                done, pending = concurrent.futures.wait(
                    pending, return_when=concurrent.futures.FIRST_COMPLETED)
                for future in done:
                    accepted, refused = record(future.result(), scratch, origin, seed, failures,
                                               accepted, refused)
        for future in concurrent.futures.as_completed(pending):
            accepted, refused = record(future.result(), scratch, origin, seed, failures, accepted,
                                       refused)
    seconds = time.monotonic() - start
    ran = accepted + refused + len(failures)
    print(f"case_fuzz_cli: {ran} mutants checked in {seconds:.1f} s: {accepted} accepted, "
          f"{refused} refused, {len(failures)} failed; {skipped[0]} more skipped (over "
          f"{MAX_CELLS} cells)"
          + (f", {stopped_early} not run (time budget {budget:.0f} s spent)" if stopped_early
             else ""), flush=True)
    if failures:
        print(f"case_fuzz_cli: FAILED, seed {seed}; failing mutants in {scratch / 'failures'}:")
        for line in failures:
            print("  " + line)
        return 1
    return 0


def record(result, scratch, origin, seed, failures, accepted, refused):
    index, name, returncode, stderr, problem, mpi_flake = result
    if mpi_flake:
        print(f"case_fuzz_cli: {name}: Open MPI failed to start; checked again", flush=True)
    mutant = scratch / name
    if problem is None:
        mutant.unlink()
        return (accepted + 1, refused) if returncode == 0 else (accepted, refused + 1)
    kept = scratch / "failures" / name
    mutant.replace(kept)
    kept.with_suffix(".stderr").write_text(stderr)
    first = stderr.strip().split("\n")[-1][:200] if stderr.strip() else "(no stderr)"
    failures.append(f"{kept} (from {origin[index].name}; GRANFLOW_FUZZ_SEED={seed} "
                    f"GRANFLOW_FUZZ_ONLY={index}): {problem}; stderr: {first}")
    print(f"case_fuzz_cli: FAIL {failures[-1]}", flush=True)
    return accepted, refused


if __name__ == "__main__":
    sys.exit(main())
