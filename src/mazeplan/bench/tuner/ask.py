"""The ``tuner-ask`` suite (``mazeplan bench tuner-ask``): how long the ordinal tuner takes per step.

On a test-suite maze with its site and the shipped model, for design spaces of 5,600, 10,800
(the default) and 100,000 points with the model's knobs: the seconds to start (every candidate's
design terms), to ask for a batch of 8 (every candidate scored by one product, the batch picked),
to refit on the maze's own results, and to tell one result. Medians (and maxima) of ``--repeat``
timed calls, in this process.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Any

import numpy as np

from mazeplan.tune.space import DesignSpace, Knob, default_space

#: The spaces timed: name -> levels per knob of the default space (same knobs, other levels).
SPACES: dict[str, dict[str, tuple[float, ...]]] = {
    "5600": {"goal": (10.0, 1000.0), "wall_bump": (-1.0, -20.0),
             "gamma": (0.5, 0.9, 0.95, 0.98, 0.99, 0.995, 0.999), "slip.oil": (0.0, 0.1, 0.2, 0.4)},
    "10800": {},
    "100000": {"goal": (10.0, 30.0, 100.0, 300.0, 1000.0), "wall_bump": (-1.0, -2.0, -5.0, -10.0, -20.0),
               "penalty.oil": (0.0, -1.0, -2.0, -3.0, -5.0, -7.0, -10.0, -15.0, -25.0, -40.0),
               "gamma": (0.5, 0.8, 0.9, 0.95, 0.97, 0.98, 0.99, 0.995, 0.998, 0.999), "slip.oil": (0.0, 0.1, 0.2, 0.4)},
}


def space_of(name: str) -> DesignSpace:
    """The timed space ``name``: the default space with some knobs' levels replaced."""
    levels = SPACES[name]
    return DesignSpace([Knob(k.name, levels.get(k.name, k.levels)) for k in default_space().knobs])


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The suite's options."""
    p.add_argument("--repeat", type=int, default=30, help="timed calls of each step (default 30)")
    p.add_argument("--out", default="benchmarks/results/tuner_ask.json", help="result JSON, a .md table beside it "
                   "(default benchmarks/results/tuner_ask.json, relative to the current folder)")


def _stats(xs: list[float]) -> dict[str, float]:
    return {"median_ms": round(1e3 * float(np.median(xs)), 3), "max_ms": round(1e3 * max(xs), 3)}


def time_space(name: str, repeat: int) -> dict[str, Any]:
    """Timings of the ordinal strategy's steps on space ``name``."""
    from mazeplan.bench.tuner.suites import candidate
    from mazeplan.tune.ordinal.search import OrdinalSearch
    from mazeplan.tune.outcome import Outcome

    space = space_of(name)
    maze, site = candidate("braided", 2002)
    scenario = site.scenario(maze)
    rng = np.random.default_rng(0)
    starts: list[float] = []
    asks: list[float] = []
    refits: list[float] = []
    tells: list[float] = []
    for r in range(max(1, repeat // 10)):
        strategy = OrdinalSearch(refit_after=8)
        t0 = time.perf_counter()
        strategy.start(space, scenario, r)
        starts.append(time.perf_counter() - t0)
        for told in range(0, 32, 8):  # 32 results, so that refits happen
            t0 = time.perf_counter()
            batch = strategy.ask_batch(8)
            (refits if told >= 8 else asks).append(time.perf_counter() - t0)
            for p in batch:
                o = Outcome(float(rng.random() > 0.2), -100.0 - 50.0 * float(rng.random()), 100.0, {}, 100, True, 3,
                            3, 0.0)
                t0 = time.perf_counter()
                strategy.tell(p, o)
                tells.append(time.perf_counter() - t0)
        for _ in range(repeat):  # no new results: the ask is the scoring and the picking alone
            t0 = time.perf_counter()
            strategy.ask_batch(8)
            asks.append(time.perf_counter() - t0)
    return {"space": name, "candidates": space.size, "start": _stats(starts), "ask_batch_8": _stats(asks),
            "ask_with_refit": _stats(refits), "tell": _stats(tells)}


def run(args: argparse.Namespace) -> int:
    """Time every space, print the table, write the JSON and the table."""
    from threadpoolctl import threadpool_limits

    with threadpool_limits(1):
        rows = [time_space(name, args.repeat) for name in SPACES]
    lines = ["| candidates | start ms | ask (batch of 8: one product + picks) ms, median / max | ask with a refit ms "
             "| tell ms |", "|---:|---:|---:|---:|---:|"]
    for r in rows:
        lines.append(f"| {r['candidates']} | {r['start']['median_ms']} | {r['ask_batch_8']['median_ms']} / "
                     f"{r['ask_batch_8']['max_ms']} | {r['ask_with_refit']['median_ms']} | {r['tell']['median_ms']} |")
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    from mazeplan.provenance import source_commit

    out.write_text(json.dumps({"command": f"mazeplan bench tuner-ask --repeat {args.repeat}",
                               "commit": source_commit(), "rows": rows}, indent=1) + "\n")
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0
