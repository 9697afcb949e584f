"""The solved grid kept per cell (``replanning._store.GridStore``): its rows against the maze's own model."""

from __future__ import annotations

import numpy as np
import pytest

from mazeplan import Dynamics, GridMDP, Maze, PolicyIteration, RewardPolicy
from mazeplan.replanning._store import BAND, GridStore


def _outcomes(succ: np.ndarray, prob: np.ndarray) -> dict[int, float]:
    out: dict[int, float] = {}
    for t, p in zip(succ.tolist(), prob.tolist()):
        if p > 0:
            out[t] = out.get(t, 0.0) + p
    return out


@pytest.mark.parametrize(("connectivity", "slip_model", "goal_row"),
                         [(4, "sideways", BAND + 3), (8, "uniform", BAND), (8, "sideways", BAND - 1)])
def test_rows_built_band_by_band_are_the_whole_models(connectivity: int, slip_model: str, goal_row: int) -> None:
    """A slippery maze taller than a band, the goal in a middle band or at a band's edge: every passable cell's
    rows (outcomes, probabilities, expected reward) are those of the GridMDP of the whole maze, and walls' rows
    earn nothing."""
    rng = np.random.default_rng(connectivity)
    h, w = 2 * BAND + 30, 17
    terrain = rng.choice(4, size=(h, w), p=[0.6, 0.2, 0.1, 0.1]).astype(np.int8)
    start, goal = (0, 0), (goal_row, 9)
    terrain[start] = terrain[goal] = 0
    dynamics = Dynamics(connectivity=connectivity, slip={"free": 0.1, "oil": 0.3}, slip_model=slip_model)
    mdp = GridMDP(Maze(terrain, start, goal), RewardPolicy(goal=100.0), dynamics, 1.0)
    store = GridStore(mdp, PolicyIteration.fast().solve(mdp))
    m = mdp.compact()
    cell = np.flatnonzero(mdp.maze.passable.ravel())  # the store index of each state
    a_count, width = m.n_actions, store.width
    assert width > 1
    for s in range(m.n_states):
        g = int(cell[s])
        for a in range(a_count):
            lo, hi = m.indptr[s * a_count + a], m.indptr[s * a_count + a + 1]
            slots = slice((g * a_count + a) * width, (g * a_count + a + 1) * width)
            assert _outcomes(store.succ[slots], store.prob[slots]) == pytest.approx(
                _outcomes(cell[m.succ[lo:hi]], m.prob[lo:hi]))
            assert store.reward[g, a, 0] == pytest.approx(m.reward[s, a], abs=1e-12)
    walls = np.flatnonzero(~mdp.maze.passable.ravel())
    assert not store.prob.reshape(-1, a_count * width)[walls].any() and not store.reward[walls].any()
