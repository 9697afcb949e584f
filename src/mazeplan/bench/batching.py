"""The ``batch`` suite: K design points of one maze, solved together vs one by one.

A design point is a reward policy and a discount (drawn with a fixed seed). "Separate" builds
each point's compact MDP and solves it, as a user without :func:`~mazeplan.solve.solve_batch`
would; "batch" is one ``solve_batch`` call. Both run in this process, alternately, after a
warm-up; each is timed ``--repeat`` times and the median is reported with the ratio.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from mazeplan.bench.cases import Case
from mazeplan.bench.ours import solver_for
from mazeplan.mdp.grid import GridMDP
from mazeplan.rewards import RewardPolicy
from mazeplan.solve import solve_batch

SOLVERS = ("vi", "mpi", "pi-exact-goal")


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Options of the suite."""
    p.add_argument("--size", type=int, default=256, help="grid side (default 256)")
    p.add_argument("-k", "--points", type=int, default=64, help="design points K (default 64)")
    p.add_argument("--kinds", nargs="+", default=["det", "oil"], choices=["det", "oil", "slip"],
                   help="maze kinds (default det oil: 10%% oil cells with slip 0.2)")
    p.add_argument("--solvers", nargs="+", default=list(SOLVERS), choices=SOLVERS,
                   help=f"solvers to time (default: {' '.join(SOLVERS)})")
    p.add_argument("--repeat", type=int, default=3, help="timed runs of each (median reported; default 3)")
    p.add_argument("--out", default="benchmarks/results", help="folder for batch.json and batch.md "
                   "(default benchmarks/results, relative to the current folder)")


def design_points(k: int, seed: int = 0) -> tuple[list[RewardPolicy], list[float]]:
    """K reward policies and discounts around the defaults (step, goal, wall bump, oil, gamma).

    Example:
        >>> policies, gammas = design_points(3)
        >>> len(policies), all(0.9 <= g <= 0.995 for g in gammas)
        (3, True)
    """
    rng = np.random.default_rng(seed)
    policies = [RewardPolicy(step=-float(rng.uniform(0.5, 2.0)), goal=float(rng.uniform(50, 400)),
                             wall_bump=-float(rng.uniform(0.0, 3.0)), penalty={"oil": -float(rng.uniform(1, 10))},
                             name=f"point{i}") for i in range(k)]
    gammas = [float(g) for g in np.round(rng.uniform(0.9, 0.995, k), 4)]
    return policies, gammas


def time_both(mdp: GridMDP, solver: Any, policies: list[RewardPolicy], gammas: list[float],
              repeat: int) -> dict[str, Any]:
    """Median seconds of K separate solves and of one batch, and their largest value difference."""
    separate_s, batch_s = [], []
    for _ in range(repeat):
        t0 = time.perf_counter()
        separate = [solver.solve(GridMDP(mdp.maze, p, mdp.dynamics, g).compact()) for p, g in zip(policies, gammas)]
        separate_s.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        batch = solve_batch(mdp, policies, gammas, solver=solver)
        batch_s.append(time.perf_counter() - t0)
    diff = max(float(np.abs(np.where(np.isfinite(a.values), a.values - b.values, 0.0)).max())
               for a, b in zip(separate, batch))
    scale = max(max(float(np.abs(s.values[np.isfinite(s.values)]).max(initial=0.0)) for s in separate), 1.0)
    sep, bat = statistics.median(separate_s), statistics.median(batch_s)
    converged = all(s.converged for s in separate) and all(s.converged for s in batch)
    return {"separate_s": sep, "batch_s": bat, "speedup": sep / bat, "separate_runs_s": separate_s,
            "batch_runs_s": batch_s, "max_diff": diff, "agree": diff <= 1e-4 * scale and converged}


def run(args: argparse.Namespace) -> int:
    """Time every (kind, solver), print the table, write batch.json and batch.md."""
    policies, gammas = design_points(args.points)
    rows = []
    for kind in args.kinds:
        case = Case(args.size, kind, 0.99, 1e-8, slip=0.2 if kind == "oil" else 0.1)
        mdp = case.mdp()
        for name in args.solvers:
            solver = solver_for(name, case)
            warm = Case(16, kind, 0.99, 1e-8, slip=case.slip).mdp()
            time_both(warm, solver, policies[:2], gammas[:2], 1)  # compiled-code cache, imports
            row = {"maze": f"{args.size}-{kind}", "solver": name, "points": args.points,
                   **time_both(mdp, solver, policies, gammas, args.repeat)}
            rows.append(row)
            print(f"{row['maze']:10s} {name:14s} separate {row['separate_s']:8.3f} s  batch {row['batch_s']:7.3f} s"
                  f"  {row['speedup']:5.2f}x", file=sys.stderr)
    table = markdown_table(rows)
    print(table)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    command = " ".join(["mazeplan", "bench", "batch", *sys.argv[3:]])
    (out / "batch.json").write_text(json.dumps({"command": command, "rows": rows}, indent=1) + "\n")
    (out / "batch.md").write_text(f"`{command}`\n\n{table}\n")
    print(f"\nwrote {out / 'batch.json'}")
    return 0 if all(r["agree"] for r in rows) else 1


def markdown_table(rows: list[dict[str, Any]]) -> str:
    """One line per (maze, solver)."""
    lines = ["| maze | solver | K | separate s | batch s | speedup | max abs dV | agree |",
             "|---|---|---:|---:|---:|---:|---:|---|"]
    for r in rows:
        lines.append(f"| {r['maze']} | {r['solver']} | {r['points']} | {r['separate_s']:.3f} | {r['batch_s']:.3f} "
                     f"| {r['speedup']:.2f}x | {r['max_diff']:.1e} | {'yes' if r['agree'] else 'NO'} |")
    return "\n".join(lines)
