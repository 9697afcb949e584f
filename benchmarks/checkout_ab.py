"""Two checkouts side by side on the solver's and the tuner's public calls: the same figures, and the same time?

For a change that should alter neither (issue 29's reorganisation of the package), each call runs in a fresh
process with each checkout's source in turns (so load drifts hit both alike), ``--repeat`` times:

- the solver benchmark's worker (``python -m mazeplan.bench.worker``: a 16 x 16 warm-up, then build + solve)
  with exact PI and VI on ``512-cost-oil-g0.99`` and exact PI on ``256-slip-g0.99``;
- ``mazeplan tune --budget 16`` (the start-up benchmark's 48 x 48 maze) and ``--budget 64``, with ``--json``:
  the best design and its outcome must be the same in both checkouts (only the seconds may differ).

Usage (alone on an idle machine, under the benchmarks' lock)::

    flock /tmp/mazeplan-bench.lock .venv/bin/python benchmarks/checkout_ab.py BEFORE_SRC AFTER_SRC [--repeat 5]

``BEFORE_SRC`` and ``AFTER_SRC`` are the ``src`` folders of the two checkouts (e.g. a ``git worktree`` of the
base commit). Writes ``benchmarks/results/checkout_ab.{json,md}``.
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
from typing import Any

SOLVES = [("pi-exact-goal", {"size": 512, "kind": "oil", "gamma": 0.99, "tol": 1e-8, "slip": 0.1, "cost": True}),
          ("vi", {"size": 512, "kind": "oil", "gamma": 0.99, "tol": 1e-8, "slip": 0.1, "cost": True}),
          ("pi-exact-goal", {"size": 256, "kind": "slip", "gamma": 0.99, "tol": 1e-8, "slip": 0.1, "cost": False})]


def source_commit(src: str) -> str:
    """The commit of the checkout holding ``src`` (``+dirty`` with uncommitted changes)."""
    head = subprocess.run(["git", "-C", src, "rev-parse", "--short=10", "HEAD"], capture_output=True, text=True)
    dirty = subprocess.run(["git", "-C", src, "status", "--porcelain", "--untracked-files=no"], capture_output=True,
                           text=True)
    return head.stdout.strip() + ("+dirty" if dirty.stdout.strip() else "")


def run(src: str, argv: list[str]) -> tuple[float, str]:
    """Wall seconds and standard output of ``python argv`` with ``src`` first on the path; the solver calls on the
    compiled kernels (``MAZEPLAN_KERNELS=compiled``: the worker's 16 x 16 warm-up then loads them in either checkout,
    as the 512 x 512 and 256 x 256 solves use them anyway)."""
    t0 = time.perf_counter()
    kernels = {"MAZEPLAN_KERNELS": "compiled"} if "mazeplan.bench.worker" in argv else {}
    done = subprocess.run([sys.executable, *argv], capture_output=True, text=True,
                          env={**os.environ, "PYTHONPATH": src, **kernels})
    return time.perf_counter() - t0, done.stdout


def calls(folder: str) -> dict[str, list[str]]:
    """The timed calls: solver entrants through the benchmark worker, then the tuning commands."""
    out = {}
    for name, case in SOLVES:
        label = f"{name} {case['size']}-{'cost-' if case['cost'] else ''}{case['kind']}-g{case['gamma']:g}"
        out[label] = ["-m", "mazeplan.bench.worker", json.dumps({"name": name, "case": case, "repeat": 1}),
                      f"{folder}/v.npy"]
    for budget in (16, 64):
        out[f"tune --budget {budget}"] = ["-m", "mazeplan.cli", "tune", f"{folder}/m48.txt", "--budget", str(budget),
                                          "--no-progress", "--json"]
    return out


def figures(label: str, stdout: str) -> Any:
    """What must not change: a solve's iterations and sweeps, a study's best design and outcome."""
    last = json.loads(stdout.strip().splitlines()[-1])
    if label.startswith("tune"):
        best = last["best"]
        return {"design": best["design"], "outcome": {k: v for k, v in best["outcome"].items() if k != "seconds"}}
    return {"iterations": last["iterations"], "sweeps": last["sweeps"]}


def seconds(label: str, wall: float, stdout: str) -> float:
    """A solve's build + solve seconds (the worker's own timing), a command's wall seconds."""
    return wall if label.startswith("tune") else float(json.loads(stdout.strip().splitlines()[-1])["total_s"])


def main() -> None:
    """Time every call with both checkouts in turns; print and write the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("before")
    ap.add_argument("after")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--out", default="benchmarks/results/checkout_ab")
    args = ap.parse_args()
    sides = {"before": args.before, "after": args.after}
    times: dict[str, dict[str, list[float]]] = {s: {} for s in sides}
    seen: dict[str, dict[str, Any]] = {s: {} for s in sides}
    load_before = os.getloadavg()
    with tempfile.TemporaryDirectory() as folder:
        subprocess.run([sys.executable, "-m", "mazeplan.cli", "generate", "multi-modal", "--rows", "48", "--cols", "48",
                        "-o", f"{folder}/m48.txt"], check=True, capture_output=True,
                       env={**os.environ, "PYTHONPATH": args.after})
        todo = calls(folder)
        for src in sides.values():  # warm-up: numba's cache, the file cache
            for argv in todo.values():
                run(src, argv)
        for _ in range(args.repeat):
            for label, argv in todo.items():
                for side, src in sides.items():
                    wall, out = run(src, argv)
                    times[side].setdefault(label, []).append(seconds(label, wall, out))
                    seen[side][label] = figures(label, out)
    lines = ["| call | before, median s | after, median s | after / before | turn by turn: median [min, max] "
             "| same figures |", "|---|---:|---:|---:|---:|---|"]
    for label in todo:
        b, a = statistics.median(times["before"][label]), statistics.median(times["after"][label])
        turns = [y / x for x, y in zip(times["before"][label], times["after"][label])]
        same = seen["before"][label] == seen["after"][label]
        lines.append(f"| {label} | {b:.3f} | {a:.3f} | {a / b:.2f} | {statistics.median(turns):.2f} "
                     f"[{min(turns):.2f}, {max(turns):.2f}] | {'yes' if same else 'NO'} |")
    table = "\n".join(lines)
    print(table)
    record = {"before": source_commit(args.before), "after": source_commit(args.after), "repeat": args.repeat,
              "load_average_before": load_before, "load_average_after": os.getloadavg(), "seconds": times,
              "figures": seen, "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())}
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.with_suffix(".json").write_text(json.dumps(record, indent=1) + "\n")
    out.with_suffix(".md").write_text(
        f"Before {record['before']}, after {record['after']}: median of {args.repeat} runs each, in turns, on "
        f"{record['date']}, load average {load_before[0]:.2f} before and {record['load_average_after'][0]:.2f} "
        f"after (`{' '.join(['benchmarks/checkout_ab.py', *sys.argv[1:]])}`):\n\n{table}\n")


if __name__ == "__main__":
    main()
