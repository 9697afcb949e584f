"""Wall and CPU time of ``mazeplan paper --quick`` as a user runs it (issue 26's goal: at most 60 s wall
on the idle 2-core machine, every section present).

Usage (on the idle machine; timed runs go under the shared benchmark lock)::

    flock /tmp/mazeplan-bench.lock .venv/bin/python benchmarks/paper_quick.py [--repeat 3]

Each run is a fresh process, ``mazeplan paper --quick --no-progress --out TMP/runN`` into a folder that
does not exist yet, after a first run that warms the compiled kernels' on-disk cache (``--cold``: that
first run starts from an empty cache and is recorded too, what a fresh clone's first run pays once).
Wall time from ``time.perf_counter``
around the process; CPU time (user + system of the process and of its worker processes, which it waits
for) from ``resource.getrusage(RUSAGE_CHILDREN)``. Records the median [min, max] of ``--repeat`` runs, each
section's seconds of the median run, the load average before and after, and the number of cores in
``benchmarks/results/paper_quick_time.{json,md}``.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

#: Issue 26's goal for the quick report, in seconds of wall time on the idle 2-core machine.
GOAL_S = 60.0


def run_once(out: Path, env: dict[str, str] | None = None) -> dict[str, object]:
    """One ``paper --quick`` in a fresh process: wall and CPU seconds, exit code and each section's seconds."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "mazeplan.cli", "paper", "--quick", "--no-progress", "--out",
                           str(out)], capture_output=True, text=True, env=env)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    sections = {}
    for line in proc.stdout.splitlines():
        parts = line.split()
        if len(parts) >= 4 and parts[0] in ("ok", "FAILED") and parts[3] == "s":
            sections[parts[1]] = float(parts[2])
    return {"wall_s": round(wall, 2), "cpu_s": round(cpu, 2), "returncode": proc.returncode, "sections": sections,
            "stderr_tail": proc.stderr[-500:]}


def _spread(xs: list[float]) -> str:
    return f"{statistics.median(xs):.1f} [{min(xs):.1f}, {max(xs):.1f}]"


def main() -> None:
    """Time the runs; print and write the record."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--cold", action="store_true", help="time the first run with an empty kernel cache "
                    "(NUMBA_CACHE_DIR a new folder: what a fresh clone's first run pays once)")
    ap.add_argument("--out", default="benchmarks/results/paper_quick_time")
    args = ap.parse_args()
    load_before = os.getloadavg()
    with tempfile.TemporaryDirectory() as tmp:
        cold = {**os.environ, "NUMBA_CACHE_DIR": str(Path(tmp) / "numba-cache")} if args.cold else None
        first = run_once(Path(tmp) / "first", cold)
        runs = [run_once(Path(tmp) / f"run{k}") for k in range(args.repeat)]
    load_after = os.getloadavg()
    walls, cpus = [r["wall_s"] for r in runs], [r["cpu_s"] for r in runs]
    median_run = sorted(runs, key=lambda r: r["wall_s"])[len(runs) // 2]
    from mazeplan.provenance import source_commit

    record = {"command": "mazeplan paper --quick --no-progress --out DIR", "commit": source_commit(),
              "repeat": args.repeat,
              "wall_s": walls, "cpu_s": cpus, "median_wall_s": statistics.median(walls),  # type: ignore[type-var]
              "median_cpu_s": statistics.median(cpus), "goal_wall_s": GOAL_S,  # type: ignore[type-var]
              "all_ok": all(r["returncode"] == 0 for r in [first, *runs]),
              "sections_of_median_run": median_run["sections"], "first_run": first if args.cold else None,
              "cores": len(os.sched_getaffinity(0)), "load_average_before": load_before,
              "load_average_after": load_after, "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())}
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.with_suffix(".json").write_text(json.dumps(record, indent=1) + "\n")
    lines = [f"`{' '.join(['benchmarks/paper_quick.py', *sys.argv[1:]])}` at {record['date']}, "
             f"code {record['commit']}, {record['cores']} cores, load average {load_before[0]:.2f} before and "
             f"{load_after[0]:.2f} after:", "",
             "| | median [min, max] of " + f"{args.repeat} runs |", "|---|---:|",
             f"| wall seconds | {_spread(walls)} |", f"| CPU seconds (user + system, with workers) | {_spread(cpus)} |"]  # type: ignore[arg-type]
    if args.cold:
        lines.append(f"| first run, empty kernel cache: wall / CPU seconds | {first['wall_s']} / {first['cpu_s']} |")
    lines += ["", f"Goal: at most {GOAL_S:g} s wall on the idle 2-core machine: "
              + ("met" if record["median_wall_s"] <= GOAL_S else "not met")  # type: ignore[operator]
              + ("" if record["all_ok"] else " (a run failed: see the JSON)") + ".", "",
              "Sections of the median run (seconds, as the command prints them): "
              + ", ".join(f"{k} {v:g}" for k, v in median_run["sections"].items()) + "."]  # type: ignore[attr-defined]
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
