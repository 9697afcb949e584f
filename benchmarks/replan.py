"""Replanning through the public call, ``replan(plan, changes)``, beside a fresh ``plan()`` of the changed maze,
D* Lite (``pathplanning``) and A* from scratch (``pyastar2d``).

Usage (one command; timed runs go under the shared benchmark lock)::

    flock /tmp/mazeplan-bench.lock .venv/bin/python benchmarks/replan.py [--size 1024] [--repeats 5]

The maze: :func:`mazeplan.bench.cases.random_maze` (``size x size``, 25 % walls, seed 0; start top left,
goal bottom right), gamma 1, tolerance 1e-6, paper-style rewards (step -1, wall bump -1, oil -5, goal +200),
deterministic (``det``) and with 10 % oil cells that slip with probability 0.2 (``oil``). Each repeat starts
from a fresh ``plan()`` (so the first replan pays the replanner's set-up, as a user's does), then, each
through ``replan(plan, changes)`` and timed as a whole (set-up, path tracing and the new ``Plan`` included):

- ``first obstacle``: the middle cell of the planned path becomes a wall (the first replan of that plan);
- ``next obstacle``: then the middle cell of the new path becomes a wall;
- ``10 scattered`` / ``100 scattered``: then that many cells drawn uniformly (seed 2 + repeat) among the
  cells other than the start and goal are flipped (passable -> wall, wall -> free) in one batch (a batch that
  would cut the goal off is refused by ``replan`` and counted as ``refused``).

Each row: the median over the repeats, and that median over the median of as many fresh ``plan()`` calls of the
maze in the same run (``ratio``; the goal of issue 27: first obstacle <= 10 %, next <= 5 % det / 10 % oil, 10
scattered <= 5 %, 100 scattered <= 25 %, none above 120 %). Every replanned plan is checked against a fresh plan
of its maze (max abs difference of the values; inf if a finite value was -inf or back).

Peers (``det`` only: both compute one shortest path, no values for other cells, no slip): ``D* Lite``:
``pathplanning.planners.search.DStarLitePlanner`` on the same 4-connected grid, unit edge costs; it is built and
planned on the unchanged maze untimed, then each batch is ``update_edges()`` (the edges into and out of the changed
cells) + ``plan()``, timed; ``A*``: ``pyastar2d.astar_path`` from scratch on the changed maze (walls inf, cells 1).
Both are ``bench`` extras. Writes ``--out`` ``.json`` and ``.md`` (default ``benchmarks/results/replan``).
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from mazeplan import Maze, MazeplanError, plan
from mazeplan.bench.cases import Case
from mazeplan.planning import Plan
from mazeplan.replanning import replan

Changes = dict[tuple[int, int], str]
CHANGES = ("first obstacle", "next obstacle", "10 scattered", "100 scattered")


def changed(maze: Maze, changes: Changes) -> Maze:
    """``maze`` with ``changes`` made."""
    terrain = np.array(maze.terrain)
    for cell, name in changes.items():
        terrain[cell] = maze.legend.code(name)
    return Maze(terrain, maze.start, maze.goal, maze.legend, maze.name)


def on_path(p: Plan) -> Changes:
    """The middle cell of ``p``'s path as a wall."""
    return {p.path.cells[len(p.path.cells) // 2]: "wall"}


def scattered(maze: Maze, k: int, seed: int) -> Changes:
    """``k`` cells (not the start or goal) flipped: passable -> wall, wall -> free."""
    h, w = maze.shape
    out: Changes = {}
    rng = np.random.default_rng(seed)
    while len(out) < k:
        cell = (int(rng.integers(h)), int(rng.integers(w)))
        if cell not in (maze.start, maze.goal):
            out[cell] = "free" if maze.terrain_name(cell) == "wall" else "wall"
    return out


def error(p: Plan, fresh: Plan) -> float:
    """Largest difference between ``p``'s values and a fresh plan's (inf where one is finite and the other not)."""
    got, want = p.solution.values, fresh.solution.values
    if not np.array_equal(np.isfinite(got), np.isfinite(want)):
        return float("inf")
    finite = np.isfinite(want)
    return float(np.abs(got[finite] - want[finite]).max(initial=0.0))


class Peers:
    """D* Lite kept across the batches of one repeat, and A* from scratch."""

    def __init__(self, maze: Maze) -> None:
        from pathplanning.planners.search.dstar_lite import DStarLitePlanner
        from pathplanning.spaces.grid2d import Grid2DSearchSpace

        h, w = maze.shape
        self.blocked = ~np.asarray(maze.passable)
        space = Grid2DSearchSpace(width=w, height=h, motions=((1, 0), (-1, 0), (0, 1), (0, -1)),
                                  occupancy=self.blocked.copy())
        self.start, self.goal = (maze.start[1], maze.start[0]), (maze.goal[1], maze.goal[0])  # (x, y)
        self.dstar = DStarLitePlanner(space, self.start, self.goal, max_materialized_nodes=h * w)
        self.dstar.plan()
        self.shape = (h, w)

    def dstar_seconds(self, changes: Changes) -> float:
        """Seconds of D* Lite's update_edges() + plan() for ``changes`` (walls: inf, opened: 1)."""
        h, w = self.shape
        updates: dict[tuple[tuple[int, int], tuple[int, int]], float] = {}
        for (r, c), name in changes.items():
            self.blocked[r, c] = name == "wall"
        for (r, c) in changes:
            for dr, dc in ((1, 0), (-1, 0), (0, 1), (0, -1)):
                rr, cc = r + dr, c + dc
                if 0 <= rr < h and 0 <= cc < w:
                    cost = float("inf") if self.blocked[r, c] or self.blocked[rr, cc] else 1.0
                    updates[((c, r), (cc, rr))] = cost
                    updates[((cc, rr), (c, r))] = cost
        t0 = time.perf_counter()
        self.dstar.update_edges([(a, b, cost) for (a, b), cost in updates.items()])
        self.dstar.plan()
        return time.perf_counter() - t0

    def astar_seconds(self) -> float:
        """Seconds of pyastar2d's A* from scratch on the current maze."""
        import pyastar2d

        weights = np.where(self.blocked, np.inf, 1.0).astype(np.float32)
        t0 = time.perf_counter()
        pyastar2d.astar_path(weights, (self.start[1], self.start[0]), (self.goal[1], self.goal[0]))
        return time.perf_counter() - t0


def run_case(case: Case, repeats: int, peers: bool) -> list[dict[str, Any]]:
    """Every change of the case, ``repeats`` times, each from a fresh plan."""
    mdp = case.mdp()
    args = (mdp.rewards, mdp.dynamics, case.gamma)
    warm = plan(Case(128, case.kind, case.gamma, case.tol, slip=case.slip).maze(), *args)  # imports, kernel caches
    replan(replan(warm, scattered(warm.mdp.maze, 1, 0) | {(0, 1): "free"})[0], {(1, 0): "free"})
    fresh_s = []
    times: dict[str, list[float]] = {name: [] for name in CHANGES}
    peer: dict[str, dict[str, list[float]]] = {"dstar": {n: [] for n in CHANGES}, "astar": {n: [] for n in CHANGES}}
    errors: dict[str, float] = dict.fromkeys(CHANGES, 0.0)
    refused = dict.fromkeys(CHANGES, 0)
    for k in range(repeats):
        t0 = time.perf_counter()
        p = plan(mdp.maze, *args)
        fresh_s.append(time.perf_counter() - t0)
        side = Peers(mdp.maze) if peers else None
        for name in CHANGES:
            changes = (on_path(p) if "obstacle" in name
                       else scattered(p.mdp.maze, int(name.split()[0]), 2 + k))
            t0 = time.perf_counter()
            try:
                new, _ = replan(p, changes)
            except MazeplanError:
                refused[name] += 1
                continue
            times[name].append(time.perf_counter() - t0)
            if k == 0:
                errors[name] = error(new, plan(new.mdp.maze, *args))
            if side is not None:
                peer["dstar"][name].append(side.dstar_seconds(changes))
                peer["astar"][name].append(side.astar_seconds())
            p = new
    fresh = statistics.median(fresh_s)
    rows = []
    for name in CHANGES:
        med = statistics.median(times[name]) if times[name] else float("nan")
        rows.append({"case": case.label, "kind": case.kind, "change": name, "repeats": repeats,
                     "replan_s": med, "replan_all_s": times[name], "fresh_plan_s": fresh, "fresh_all_s": fresh_s,
                     "ratio": med / fresh, "refused": refused[name], "max_abs_error": errors[name],
                     **{f"{who}_s": statistics.median(v[name]) if v[name] else None for who, v in peer.items()}})
        print(_line(rows[-1]), flush=True)
    return rows


def _ms(x: float | None) -> str:
    return "-" if x is None else f"{1000 * x:.1f}"


def _line(row: dict[str, Any]) -> str:
    return (f"| {row['case']} | {row['change']} | {_ms(row['replan_s'])} | {row['fresh_plan_s']:.2f} | "
            f"{100 * row['ratio']:.1f} % | {_ms(row['dstar_s'])} | {_ms(row['astar_s'])} | {row['refused']} | "
            f"{row['max_abs_error']:.1e} |")


HEAD = ("| case | change | replan(plan, changes) ms | fresh plan() s | ratio | D* Lite ms | A* ms | refused | "
        "max abs error |\n|---|---|---:|---:|---:|---:|---:|---:|---:|")


def main() -> None:
    """Run both cases, print and write the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=1024)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--no-peers", action="store_true", help="skip D* Lite and A* (the bench extras)")
    ap.add_argument("--out", default="benchmarks/results/replan")
    args = ap.parse_args()
    print(HEAD, flush=True)
    rows = []
    for case in (Case(args.size, "det", 1.0, 1e-6), Case(args.size, "oil", 1.0, 1e-6, slip=0.2)):
        rows += run_case(case, args.repeats, peers=case.kind == "det" and not args.no_peers)
    commit = subprocess.run(["git", "describe", "--always", "--dirty"], capture_output=True, text=True).stdout.strip()
    table = "\n".join([HEAD, *(_line(r) for r in rows)])
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    record = {"command": " ".join(sys.argv), "commit": commit, "rows": rows}
    out.with_suffix(".json").write_text(json.dumps(record, indent=1) + "\n")
    out.with_suffix(".md").write_text(f"Medians of {args.repeats} repeats (`{' '.join(sys.argv)}`, {commit}); ratio "
                                      "against the median of as many fresh plan() calls in the same run:"
                                      f"\n\n{table}\n")


if __name__ == "__main__":
    main()
