"""Both ends of the kernel choice (issue 25, item 1): a 16-point study's start-up and a whole table.

The kernels are chosen by the work a call declares (:func:`mazeplan._kernels.expecting`): the numpy
twins for a few solves of a small maze (no numba import), the compiled kernels once a study's budget or a
table's points repay their start-up. Each end runs in a fresh process, as a user runs it, under
``MAZEPLAN_KERNELS=auto`` (the rule) and under each fixed choice (``numpy``, ``compiled``), in turns.

The maze is fixed by rule before any run: ``mazeplan generate multi-modal --rows 48 --cols 48`` at seed 0
(the start-up benchmark's tuning maze). The table is ``--points`` points of the default design space
(default all 10,800, in index order), evaluated as the tuner benchmark's ground truth evaluates them
(:func:`mazeplan.bench.tuner.truth.evaluate_table`).

Usage (timed runs go under the shared benchmark lock, on an idle machine)::

    flock /tmp/mazeplan-bench.lock .venv/bin/python benchmarks/kernel_choice.py [--repeat 3] [--points 10800]

Writes ``benchmarks/results/kernel_choice.{json,md}``: the median wall time of each end under each choice,
and the rule's ratio to the better fixed choice (1.0 = the rule picks the faster side).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

CHOICES = ("auto", "numpy", "compiled")
TABLE = ("from mazeplan import load_maze; from mazeplan.bench.tuner.truth import evaluate_table; "
         "from mazeplan.tune.scenario import Scenario; from mazeplan.tune.space import default_space; "
         "evaluate_table(Scenario.default(load_maze({maze!r})), default_space(), range({points}))")


def timed(argv: list[str], kernels: str) -> float:
    """Wall seconds of ``python argv`` in a fresh process with ``MAZEPLAN_KERNELS=kernels``."""
    env = {**os.environ, "MAZEPLAN_KERNELS": kernels}
    t0 = time.perf_counter()
    subprocess.run([sys.executable, *argv], check=True, env=env, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main() -> None:
    """Time both ends under every choice; print and write the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--points", type=int, default=10_800)
    ap.add_argument("--out", default="benchmarks/results/kernel_choice")
    args = ap.parse_args()
    load_before = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as tmp:
        maze = str(Path(tmp) / "m48.txt")
        subprocess.run([sys.executable, "-m", "mazeplan.cli", "generate", "multi-modal", "--rows", "48", "--cols",
                        "48", "--seed", "0", "-o", maze], check=True, stdout=subprocess.DEVNULL)
        ends = {"tune --budget 16": ["-m", "mazeplan.cli", "tune", maze, "--budget", "16", "--no-progress"],
                f"table of {args.points} points": ["-c", TABLE.format(maze=maze, points=args.points)]}
        for argv in ends.values():  # compile and cache the kernels once, untimed
            timed(argv[:4] + ["--budget", "2", "--no-progress"] if argv[0] == "-m" else argv, "compiled")
        runs: dict[str, dict[str, list[float]]] = {end: {c: [] for c in CHOICES} for end in ends}
        for _ in range(args.repeat):
            for end, argv in ends.items():
                for choice in CHOICES:
                    runs[end][choice].append(timed(argv, choice))
    rows = []
    for end, by in runs.items():
        med = {c: statistics.median(v) for c, v in by.items()}
        rows.append({"end": end, **{f"{c}_s": med[c] for c in CHOICES},
                     "auto_vs_best": med["auto"] / min(med["numpy"], med["compiled"]), "runs": by})
    from mazeplan.provenance import source_commit

    load, commit = os.getloadavg()[0], source_commit()
    lines = [f"Kernel choice at both ends (48 x 48 multi-modal, seed 0), medians of {args.repeat} fresh processes; "
             f"code {commit}; load {load_before:.2f} before and {load:.2f} at the end; `{' '.join(sys.argv)}`", "",
             "| end | auto (s) | numpy twins (s) | compiled (s) | auto / best fixed |", "|---|---:|---:|---:|---:|"]
    lines += [f"| {r['end']} | {r['auto_s']:.2f} | {r['numpy_s']:.2f} | {r['compiled_s']:.2f} | "
              f"{r['auto_vs_best']:.2f} |" for r in rows]
    text = "\n".join(lines)
    print(text)
    Path(args.out + ".md").write_text(text + "\n")
    Path(args.out + ".json").write_text(json.dumps({"command": sys.argv, "commit": commit, "load_before": load_before,
                                                    "load": load, "rows": rows}, indent=1))


if __name__ == "__main__":
    main()
