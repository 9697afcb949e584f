"""The cost of a robot's footprint (issue 32): ``Maze.inflated`` with and without the cost layer against
``plan()`` of the inflated maze.

Usage::

    PYTHONPATH=src .venv/bin/python benchmarks/inflation.py [SIZE] [CONNECTIVITY]   # default 4096 4

The maze: SIZE x SIZE with 2 % single-cell posts (seed 0), start and goal in opposite corners; the robot's
radius 1.5 cells, the inflation radius 4 cells (scaling 0.5 per cell). ``plan()`` runs exact policy
iteration (``PolicyIteration.fast()``, what ``solve`` runs) on deterministic moves at gamma 1 and includes
building the model and tracing the path. Inflation is timed best of 2, the solve once.
"""

from __future__ import annotations

import sys
import time

import numpy as np

from mazeplan import Dynamics, Maze, RewardPolicy
from mazeplan.planning import plan
from mazeplan.solve import PolicyIteration


def main(size: int = 4096, connectivity: int = 4) -> None:
    """Print the three timings."""
    rng = np.random.default_rng(0)
    terrain = (rng.random((size, size)) < 0.02).astype(np.int8)
    terrain[:8, :8] = 0
    terrain[-8:, -8:] = 0
    maze = Maze(terrain, (2, 2), (size - 3, size - 3), name=f"posts{size}")
    inflated = maze
    for label, kw in (("Maze.inflated, inscribed cells only", {}),
                      ("Maze.inflated with the cost layer", {"inflation_radius": 4.0, "cost_scaling": 0.5})):
        seconds = []
        for _ in range(2):
            t = time.perf_counter()
            inflated = maze.inflated(1.5, **kw)
            seconds.append(time.perf_counter() - t)
        print(f"{label}: {min(seconds):.2f} s", flush=True)
    t = time.perf_counter()
    p = plan(inflated, RewardPolicy(step=-1.0, goal=0.0, wall_bump=-1.0),
             Dynamics(connectivity=connectivity, deterministic_all=True), 1.0, PolicyIteration.fast())
    print(f"plan() of the inflated maze ({connectivity}-connected): {time.perf_counter() - t:.2f} s, "
          f"reached {p.path.reached}", flush=True)


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:3]))
