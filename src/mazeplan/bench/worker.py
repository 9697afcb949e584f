"""Run one benchmark entrant on one case in this process: ``python -m mazeplan.bench.worker SPEC OUT``.

SPEC is JSON {"name", "case": {...}, "repeat"}; prints one JSON line with the median times, the
peak resident memory and the baseline before the run; saves the values to OUT (.npy).
"""

from __future__ import annotations

import json
import resource
import statistics
import sys
from typing import Any

import numpy as np

from mazeplan._kernels import compiled, expecting
from mazeplan.bench.cases import Case


def rss_now() -> int:
    """Current resident set size in bytes (Linux /proc; 0 elsewhere)."""
    try:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * resource.getpagesize()
    except OSError:
        return 0


def run(name: str, case: Case) -> dict[str, Any]:
    """One run of entrant ``name``."""
    from mazeplan.bench.ours import OURS, run_ours
    from mazeplan.bench.peers import run_peer

    return run_ours(name, case) if name in OURS else run_peer(name, case)


def main(argv: list[str]) -> int:
    """Entry point."""
    spec = json.loads(argv[0])
    case = Case(**spec["case"])
    name = spec["name"]
    # warm-up: imports, and the kernels the case runs on (compiled ones loaded from numba's cache: a 16 x 16 maze
    # alone would run on the numpy twins and leave that to the first timed run)
    with expecting(10**9 if compiled(int(case.maze().passable.sum())) else 1):
        run(name, case.warm_up())
    base = rss_now()
    runs = [run(name, case) for _ in range(int(spec.get("repeat", 1)))]
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    totals = [r["build_s"] + r["solve_s"] for r in runs]
    last = runs[-1]
    if last.get("values") is not None:
        np.save(argv[1], np.asarray(last["values"], dtype=np.float64))
    out = {"total_s": statistics.median(totals), "build_s": statistics.median(r["build_s"] for r in runs),
           "solve_s": statistics.median(r["solve_s"] for r in runs), "runs_s": totals,
           "iterations": last.get("iterations"), "sweeps": last.get("sweeps"), "converged": last.get("converged"),
           "states": last.get("states"), "peak_rss": peak, "base_rss": base}
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
