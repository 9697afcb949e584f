"""Generated small mazes and MDPs for the solver-core tests."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from mazeplan import Dynamics, GridMDP, Maze, RewardPolicy


@st.composite
def grid_mdps(draw: st.DrawFn, max_side: int = 7, gammas: tuple[float, ...] = (0.9, 0.99, 1.0)) -> GridMDP:
    """A random terrain grid (walls, speed bumps, oil) with random dynamics, rewards and gamma."""
    h = draw(st.integers(1, max_side))
    w = draw(st.integers(2 if h == 1 else 1, max_side))
    seed = draw(st.integers(0, 2**31 - 1))
    rng = np.random.default_rng(seed)
    terrain = rng.choice(4, size=(h, w), p=[0.55, 0.2, 0.1, 0.15]).astype(np.int8)
    terrain[0, 0] = terrain[-1, -1] = 0
    slip = draw(st.sampled_from([0.0, 0.1, 0.5]))
    dynamics = Dynamics(connectivity=draw(st.sampled_from([4, 8])), slip={"free": slip, "oil": 0.3},
                        slip_model=draw(st.sampled_from(["sideways", "uniform"])), deterministic_all=True)
    if draw(st.booleans()):
        dynamics = Dynamics.deterministic(dynamics.connectivity)
    rewards = RewardPolicy(step=-1.0, goal=draw(st.sampled_from([0.0, 50.0, 200.0])), wall_bump=-1.0,
                           penalty={"speed_bump": -draw(st.integers(0, 10)), "oil": -draw(st.integers(0, 5))})
    return GridMDP(Maze(terrain, (0, 0), (h - 1, w - 1)), rewards, dynamics, draw(st.sampled_from(gammas)))
