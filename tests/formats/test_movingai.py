"""Policy iteration against the Moving AI benchmark's published optimal lengths (Sturtevant 2012).

With step reward -1 per unit length, goal reward 0, gamma = 1 and 8-connected moves without
corner cutting, the optimal value at the start is minus the optimal octile length.
"""

from __future__ import annotations

import numpy as np
import pytest

from mazeplan import Dynamics, GridMDP, PolicyIteration, RewardPolicy, load_maze
from mazeplan.formats.movingai import read_scen
from mazeplan.rollout import greedy_path

MAPS = ["mazes/maze512-1-0", "mazes/maze512-8-0", "rooms/16room_000", "dao/arena2", "da2/ca_cave", "bg512/AR0011SR"]
SHORTEST = RewardPolicy(step=-1.0, goal=0.0, wall_bump=-1.0)


def last_digit_unit(text: str) -> float:
    """One unit in the last printed digit of a length as written in the .scen file."""
    return 10.0 ** -len(text.split(".")[1]) if "." in text else 1.0


def sample_lines(path, per_map: int) -> list[int]:
    """Line indices spread over all buckets: the first line of evenly spaced buckets."""
    problems = read_scen(path)
    buckets = sorted({p.bucket for p in problems})
    chosen = [buckets[int(i)] for i in np.linspace(0, len(buckets) - 1, per_map)]
    return [next(i for i, p in enumerate(problems) if p.bucket == b) for b in chosen]


@pytest.mark.parametrize("name", MAPS)
def test_value_at_start_is_minus_optimal_length(movingai_dir, name):
    scen = movingai_dir / "scenarios" / f"{name}.map.scen"
    raw = [line.split()[-1] for line in scen.read_text().splitlines()[1:] if line.strip()]
    problems = read_scen(scen)
    for k in sample_lines(scen, per_map=6):
        maze = load_maze(movingai_dir / "maps" / f"{name}.map", scen=scen, scen_index=k)
        mdp = GridMDP(maze, SHORTEST, Dynamics(connectivity=8), gamma=1.0)
        sol = PolicyIteration(evaluation="exact").solve(mdp)
        unit = last_digit_unit(raw[k])
        optimal = problems[k].optimal_length
        assert sol.converged
        assert abs(-sol.values[mdp.start_state] - optimal) <= unit, (name, k)
        path = greedy_path(mdp, sol.policy)
        assert path.reached and abs(path.length - optimal) <= unit, (name, k)


def test_iterative_policy_iteration_matches_too(movingai_dir):
    name = "dao/arena2"
    scen = movingai_dir / "scenarios" / f"{name}.map.scen"
    problems = read_scen(scen)
    k = len(problems) - 1
    maze = load_maze(movingai_dir / "maps" / f"{name}.map", scen=scen, scen_index=k)
    mdp = GridMDP(maze, SHORTEST, Dynamics(connectivity=8), gamma=1.0)
    sol = PolicyIteration(evaluation="iterative", theta=1e-10).solve(mdp)
    assert abs(-sol.values[mdp.start_state] - problems[k].optimal_length) <= 1e-2
