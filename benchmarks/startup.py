"""Start-up time of the light commands, beside bare Python and ``import numpy`` (the floor and a peer).

Usage (timed runs go under the shared benchmark lock)::

    flock /tmp/mazeplan-bench.lock .venv/bin/python benchmarks/startup.py [--repeat 15] [--python LABEL=PYTHON ...]

Each command runs ``--repeat`` times in a fresh process, in turns (so load drifts hit every command
alike); the table gives the median wall time. ``--python LABEL=PYTHON`` adds interpreters of
other checkouts (for a before/after comparison; PYTHON may be a wrapper script that sets
``PYTHONPATH``). Writes ``benchmarks/results/startup.{json,md}``.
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
}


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
        for p in pythons:  # warm up: the file cache, and a first generate for show to read
            subprocess.run([p, *(a.format(dir=folder) for a in COMMANDS["mazeplan generate perfect"])], check=True,
                           capture_output=True)
        for _ in range(args.repeat):
            for p in pythons:
                for name, argv in COMMANDS.items():
                    t0 = time.perf_counter()
                    subprocess.run([p, *(a.format(dir=folder) for a in argv)], check=True, capture_output=True)
                    times[p][name].append(time.perf_counter() - t0)
    medians = {p: {c: statistics.median(v) for c, v in t.items()} for p, t in times.items()}
    head = "| command | " + " | ".join(labels[p] for p in pythons) + " |"
    lines = [head, "|---|" + "---:|" * len(pythons)]
    lines += [f"| `{c}` | " + " | ".join(f"{medians[p][c]:.3f}" for p in pythons) + " |" for c in COMMANDS]
    table = "\n".join(lines)
    print(table)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.with_suffix(".json").write_text(json.dumps({"repeat": args.repeat, "labels": labels, "seconds": times,
                                                    "median": medians}, indent=1) + "\n")
    out.with_suffix(".md").write_text(f"Median wall seconds of {args.repeat} runs each "
                                      f"(`{' '.join(sys.argv)}`):\n\n{table}\n")


if __name__ == "__main__":
    main()
