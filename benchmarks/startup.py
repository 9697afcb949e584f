"""Start-up time of the light commands and of small solves and studies, beside bare Python and
``import numpy`` (the floor and a peer).

The mazes are fixed by rule before any run: ``mazeplan generate multi-modal`` at seed 0, 64 x 64 for
the solves (issue 21's goal: at most 0.4 s) and 48 x 48 for ``tune --budget 16`` (issue 18's: 1.0 s).

Usage (timed runs go under the shared benchmark lock)::

    flock /tmp/mazeplan-bench.lock .venv/bin/python benchmarks/startup.py [--repeat 15] [--python LABEL=PYTHON ...]

Each command runs ``--repeat`` times in a fresh process, in turns (so load drifts hit every command
alike); the table gives the median wall time [first, third quartile] and its ratio to ``import
numpy`` in the same turns (the peer: on a loaded machine the ratio carries over, the seconds do
not). ``--python LABEL=PYTHON`` adds interpreters of other checkouts (for a before/after
comparison; PYTHON may be a wrapper script that sets ``PYTHONPATH``). Writes ``benchmarks/results/startup.{json,md}``.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

COMMANDS = {
    "python -c pass": ["-c", "pass"],
    "python -c 'import numpy'": ["-c", "import numpy"],
    "mazeplan --help": ["-m", "mazeplan.cli", "--help"],
    "mazeplan generate perfect": ["-m", "mazeplan.cli", "generate", "perfect", "-o", "{dir}/p.txt"],
    "mazeplan show": ["-m", "mazeplan.cli", "show", "{dir}/p.txt"],
    "mazeplan solve (64 x 64)": ["-m", "mazeplan.cli", "solve", "{dir}/m64.txt"],
    "python -c 'mazeplan.plan(...)' (64 x 64)": ["-c", "import mazeplan; "
                                                 "mazeplan.plan(mazeplan.load_maze('{dir}/m64.txt'))"],
    "mazeplan tune --budget 16 (48 x 48)": ["-m", "mazeplan.cli", "tune", "{dir}/m48.txt", "--budget", "16",
                                            "--no-progress"],
}

#: The mazes the commands read, written (and every command run once, untimed) before the timed turns.
SETUP = [["-m", "mazeplan.cli", "generate", "perfect", "-o", "{dir}/p.txt"],
         ["-m", "mazeplan.cli", "generate", "multi-modal", "--rows", "64", "--cols", "64", "-o", "{dir}/m64.txt"],
         ["-m", "mazeplan.cli", "generate", "multi-modal", "--rows", "48", "--cols", "48", "-o", "{dir}/m48.txt"]]


def main() -> None:
    """Time every command with every interpreter; print and write the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=15)
    ap.add_argument("--python", nargs="*", default=[], metavar="LABEL=PYTHON",
                    help="other interpreters to time beside this one")
    ap.add_argument("--out", default="benchmarks/results/startup")
    args = ap.parse_args()
    labels = {sys.executable: "this checkout"}
    for item in args.python:
        label, _, path = item.rpartition("=")
        labels[path] = label or path
    pythons = list(labels)
    times: dict[str, dict[str, list[float]]] = {p: {c: [] for c in COMMANDS} for p in pythons}
    with tempfile.TemporaryDirectory() as folder:
        for p in pythons:  # warm up: the mazes, the file cache and numba's on-disk cache
            for argv in [*SETUP, *COMMANDS.values()]:
                subprocess.run([p, *(a.format(dir=folder) for a in argv)], check=True, capture_output=True)
        for _ in range(args.repeat):
            for p in pythons:
                for name, argv in COMMANDS.items():
                    t0 = time.perf_counter()
                    subprocess.run([p, *(a.format(dir=folder) for a in argv)], check=True, capture_output=True)
                    times[p][name].append(time.perf_counter() - t0)
    medians = {p: {c: statistics.median(v) for c, v in t.items()} for p, t in times.items()}
    quartiles = {p: {c: statistics.quantiles(v, n=4)[::2] if len(v) > 1 else [v[0]] * 2 for c, v in t.items()}
                 for p, t in times.items()}
    head = "| command | " + " | ".join(f"{labels[p]} | x numpy" for p in pythons) + " |"
    lines = [head, "|---|" + "---:|---:|" * len(pythons)]
    peer = "python -c 'import numpy'"
    lines += [f"| `{c}` | " + " | ".join(f"{medians[p][c]:.3f} [{quartiles[p][c][0]:.3f}, {quartiles[p][c][1]:.3f}] | "
                                         f"{medians[p][c] / medians[p][peer]:.2f}" for p in pythons) + " |"
              for c in COMMANDS]
    table = "\n".join(lines)
    print(table)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.with_suffix(".json").write_text(json.dumps({"repeat": args.repeat, "labels": labels, "seconds": times,
                                                    "median": medians}, indent=1) + "\n")
    out.with_suffix(".md").write_text(f"Median wall seconds [quartiles] of {args.repeat} runs each, and the ratio to "
                                      f"`import numpy` in the same turns "
                                      f"(`{' '.join(sys.argv)}`):\n\n{table}\n")


if __name__ == "__main__":
    main()
