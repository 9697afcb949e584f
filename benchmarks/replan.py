"""Replanning after a map change, beside a fresh solve of the changed maze and scipy's Dijkstra.

Usage (timed runs go under the shared benchmark lock)::

    flock /tmp/mazeplan-bench.lock .venv/bin/python benchmarks/replan.py [--size 1024] [--repeat 5]

The cases, fixed before any run (issue 21 item 1): the benchmark's ``size x size`` random maze
(:func:`mazeplan.bench.mazes.random_maze`, 25 % walls, seed 0; start top left, goal bottom right),
gamma 1, tolerance 1e-6, paper-style rewards (step -1, wall bump -1, oil -5, goal +200), both
deterministic and with 10 % oil cells that slip with probability 0.2. The changes, each made on the
solved maze and undone again before the next (so every repeat starts from the same solution):

- ``one cell``: ``repeat`` cells drawn uniformly (seed 1) among the cells other than the start and
  goal, each flipped on its own (a passable cell becomes a wall, a wall becomes free);
- ``100 cells``: 100 cells drawn the same way (seed 2), flipped in one batch, ``repeat`` times;
- ``wall across``: the cells of the row through the middle cell of the optimal path, from a quarter
  to three quarters of the width, set to wall (the start and goal kept), ``repeat`` times.

Each row gives the median of ``repeat`` replans (:meth:`Replanner.replan
<mazeplan.solve.Replanner.replan>`, its own ``seconds``) and the states it touched, against the
median of ``repeat`` fresh solves of the unchanged maze by :meth:`PolicyIteration.fast()
<mazeplan.solve.PolicyIteration.fast>` measured in the same run (``solve`` seconds; building the
GridMDP not counted). Every changed maze is also solved fresh once and the replanned values compared
(max abs difference). On the deterministic maze, scipy's Dijkstra (``scipy.sparse.csgraph.dijkstra``
from the goal on the reversed move graph, the graph built beforehand and not timed) solves every
changed maze from scratch: the anchor that D* Lite / LPA* are measured against (no maintained Python
D* Lite or LPA* could be found to install: the package lists hold none; the one ``dstar`` is an
unrelated library). Writes
``benchmarks/results/replan.{json,md}``.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from mazeplan import GridMDP, Maze, PolicyIteration
from mazeplan.bench.mazes import Case
from mazeplan.solve import Replanner

Changes = dict[tuple[int, int], str]


def flips(maze: Maze, cells: np.ndarray) -> tuple[Changes, Changes]:
    """The changes that flip ``cells`` [k, 2] (passable -> wall, wall -> free) and the changes that undo them."""
    do, undo = {}, {}
    for r, c in cells:
        cell = (int(r), int(c))
        name = maze.terrain_name(cell)
        do[cell] = "free" if name == "wall" else "wall"
        undo[cell] = name
    return do, undo


def drawn_cells(maze: Maze, k: int, seed: int) -> np.ndarray:
    """``k`` distinct cells drawn uniformly among those other than the start and goal.  # [k, 2]"""
    h, w = maze.shape
    flat = np.random.default_rng(seed).choice(h * w - 2, size=k, replace=False)
    skip = sorted((maze.start[0] * w + maze.start[1], maze.goal[0] * w + maze.goal[1]))
    for s in skip:  # draw among the h * w - 2 others: shift past the start and goal
        flat = np.where(flat >= s, flat + 1, flat)
    return np.column_stack([flat // w, flat % w])


def wall_across(mdp: GridMDP, policy: np.ndarray) -> tuple[Changes, Changes]:
    """A wall along the row of the optimal path's middle cell, over the middle half of the width."""
    path, s = [mdp.start_state], mdp.start_state
    while s != mdp.goal_state and len(path) <= mdp.n_states:
        s = int(mdp.moves.target[s, policy[s]])  # the intended move: the path of the deterministic twin
        path.append(s)
    r, _ = mdp.cell_of(path[len(path) // 2])
    w = mdp.maze.shape[1]
    cells = [(r, c) for c in range(w // 4, 3 * w // 4) if (r, c) not in (mdp.maze.start, mdp.maze.goal)]
    do = {cell: "wall" for cell in cells if mdp.maze.terrain_name(cell) != "wall"}
    return do, {cell: mdp.maze.terrain_name(cell) for cell in do}


def changed_mdp(mdp: GridMDP, changes: Changes) -> GridMDP:
    """``mdp`` with ``changes`` made, built from scratch."""
    terrain = np.array(mdp.maze.terrain)
    for cell, name in changes.items():
        terrain[cell] = mdp.maze.legend.code(name)
    maze = Maze(terrain, mdp.maze.start, mdp.maze.goal, mdp.maze.legend, mdp.maze.name)
    return GridMDP(maze, mdp.rewards, mdp.dynamics, mdp.gamma)


def dijkstra_seconds(mdp: GridMDP) -> tuple[float, np.ndarray]:
    """Seconds of scipy's Dijkstra from the goal over the reversed moves (graph built untimed), and the distances."""
    blocked = mdp.moves.blocked.ravel()
    rows = np.repeat(np.arange(mdp.n_states), mdp.n_actions)[~blocked]
    graph = csr_matrix((np.ones(rows.size), (mdp.moves.target.ravel()[~blocked], rows)),
                       shape=(mdp.n_states, mdp.n_states))
    t0 = time.perf_counter()
    distance = dijkstra(graph, indices=mdp.goal_state)
    return time.perf_counter() - t0, distance


def max_error(replanner: Replanner, fresh: np.ndarray) -> float:
    """Largest difference between the replanned values and a fresh solve's (where finite)."""
    got = replanner.solution.values
    finite = np.isfinite(fresh)
    if not np.array_equal(np.isfinite(got), finite):
        return float("inf")
    return float(np.abs(got[finite] - fresh[finite]).max(initial=0.0))


def run_case(case: Case, repeat: int) -> list[dict[str, object]]:
    """Every change of the case: medians of ``repeat`` replans against ``repeat`` fresh solves."""
    mdp = case.mdp()
    solver = PolicyIteration.fast(theta=case.tol)
    solver.solve(case.warm_up().mdp())  # compiled-code cache, imports
    solves = [solver.solve(mdp) for _ in range(repeat)]
    fresh_s = statistics.median(s.seconds for s in solves)
    replanner = Replanner(mdp, solves[0], theta=case.tol)
    replanner.replan(flips(mdp.maze, drawn_cells(mdp.maze, 1, 0))[0])  # warm up the replanning kernels
    replanner = Replanner(mdp, solves[0], theta=case.tol)
    one = [flips(mdp.maze, cell[None]) for cell in drawn_cells(mdp.maze, repeat, 1)]
    scattered = flips(mdp.maze, drawn_cells(mdp.maze, 100, 2))
    across = wall_across(mdp, solves[0].policy)
    plans = {"one cell": one, "100 cells": [scattered] * repeat, "wall across": [across] * repeat}
    rows = []
    for name, batches in plans.items():
        reports, errors, dijkstras = [], [], []
        for k, (do, undo) in enumerate(batches):
            reports.append(replanner.replan(do))
            if k == 0 or name == "one cell":
                new = changed_mdp(mdp, do)
                errors.append(max_error(replanner, solver.solve(new).values))
                if case.kind == "det":
                    dijkstras.append(dijkstra_seconds(new)[0])
            replanner.replan(undo)
        replan_s = statistics.median(r.seconds for r in reports)
        rows.append({"case": case.label, "change": name, "cells": len(batches[0][0]), "repeat": repeat,
                     "replan_s": replan_s, "replan_all_s": [r.seconds for r in reports],
                     "touched": int(statistics.median(r.touched for r in reports)),
                     "touched_max": max(r.touched for r in reports), "states": mdp.n_states,
                     "fresh_solve_s": fresh_s, "fresh_all_s": [s.seconds for s in solves],
                     "ratio": replan_s / fresh_s, "max_abs_error": max(errors),
                     "dijkstra_s": statistics.median(dijkstras) if dijkstras else None})
        print(_line(rows[-1]), flush=True)
    return rows


def _line(row: dict[str, object]) -> str:
    dij = row["dijkstra_s"]
    return (f"| {row['case']} | {row['change']} ({row['cells']}) | {1000 * float(row['replan_s']):.1f} | "  # type: ignore[arg-type]
            f"{row['touched']} ({row['touched_max']} max) | {float(row['fresh_solve_s']):.2f} | "  # type: ignore[arg-type]
            f"{100 * float(row['ratio']):.2f} % | "  # type: ignore[arg-type]
            f"{'-' if dij is None else f'{1000 * float(dij):.0f}'} | {float(row['max_abs_error']):.1e} |")  # type: ignore[arg-type]


HEAD = ("| case | change (cells) | replan ms | states touched | fresh solve s | replan / fresh | "
        "scipy Dijkstra ms | max abs error |\n|---|---|---:|---:|---:|---:|---:|---:|")


def main() -> None:
    """Run both cases, print and write the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=1024)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--out", default="benchmarks/results/replan")
    args = ap.parse_args()
    print(HEAD, flush=True)
    rows = []
    for case in (Case(args.size, "det", 1.0, 1e-6), Case(args.size, "oil", 1.0, 1e-6, slip=0.2)):
        rows += run_case(case, args.repeat)
    commit = subprocess.run(["git", "describe", "--always", "--dirty"], capture_output=True, text=True).stdout.strip()
    table = "\n".join([HEAD, *(_line(r) for r in rows)])
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    record = {"command": " ".join(sys.argv), "commit": commit, "rows": rows}
    out.with_suffix(".json").write_text(json.dumps(record, indent=1) + "\n")
    out.with_suffix(".md").write_text(f"Medians of {args.repeat} replans each (`{' '.join(sys.argv)}`, {commit}); "
                                      "replan / fresh against the median of as many fresh solves in the same run:"
                                      f"\n\n{table}\n")


if __name__ == "__main__":
    main()
