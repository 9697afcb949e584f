"""Exact evaluation by the policy's own blocks equals the exact (rational) solution of the whole system."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from mazeplan import Dynamics, GridMDP, Maze, PolicyIteration, RewardPolicy
from mazeplan._kernels.bellman_np import q_values
from mazeplan.solve._engine import columns as cl
from mazeplan.solve._engine import loops, structured
from mazeplan.solve._engine.prepare import prepare

from ..exact import policy_values
from ..strategies import grid_mdps


def _policy(mdp: GridMDP, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """A random policy (proper on the evaluated states at gamma = 1) and the states to evaluate."""
    prep = prepare(mdp.compact(), "goal")
    rng = np.random.default_rng(seed)
    policy = rng.integers(0, mdp.n_actions, size=mdp.n_states)
    if mdp.gamma < 1.0:
        return policy, np.flatnonzero(~prep.mdp.terminal)
    return cl.proper_start(prep, policy), prep.active


def _slow_maze() -> GridMDP:
    """A maze on which a random policy at gamma = 1 takes up to 1.8e9 steps (condition number 1e10)."""
    terrain = np.array([[0, 3, 0, 2, 3, 0, 0, 0], [0, 0, 0, 0, 0, 0, 2, 0], [0, 1, 1, 1, 3, 0, 0, 0],
                        [0, 0, 0, 0, 1, 0, 1, 0], [0, 0, 0, 0, 0, 1, 3, 0], [3, 1, 3, 0, 0, 0, 1, 0],
                        [0, 0, 0, 0, 1, 1, 0, 1], [0, 1, 0, 0, 0, 0, 0, 0]], dtype=np.int8)
    return GridMDP(Maze(terrain, (0, 0), (7, 7)), RewardPolicy(goal=0.0, penalty={"speed_bump": 0, "oil": 0}),
                   Dynamics(connectivity=8, slip={"free": 0.1, "oil": 0.3}, slip_model="uniform",
                            deterministic_all=True), 1.0)


@settings(max_examples=60, deadline=None)
@given(grid_mdps(max_side=9, gammas=(0.5, 0.95, 1.0)), st.sampled_from([1, 2, 3, 8, 512]), st.integers(0, 999),
       st.booleans())
@example(_slow_maze(), 512, 0, False)
@example(_slow_maze(), 1, 0, True)
def test_blocks_equal_exact_values(mdp: GridMDP, dense_max: int, seed: int, subset: bool) -> None:
    """Blocks of every size: dense_max 1 sends every block of two or more states (with everything
    upstream of it) to the sparse solve, 512 solves every block of these mazes densely; ``subset``
    evaluates on the policy's subsystem of the states (as for a few states of many).

    Against the exact (rational) solution. The dense blocks and single states are accurate entry by
    entry, relative to the values of the same policy with every reward made negative (``magnitude``),
    however ill-conditioned the system (at gamma = 1 a random policy can take 1e9 steps, condition
    number 1e10); SuperLU's error is bounded by the condition number, at most twice the largest
    number of steps, itself at most the largest magnitude (every step costs at least 1).
    """
    policy, states = _policy(mdp, seed)
    c = mdp.compact()
    values = np.zeros((c.n_states, 1))
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(structured, "DENSE_MAX", dense_max)
        mp.setattr(structured, "SUBSET", 0 if subset else structured.SUBSET)
        structured.evaluate(c.indptr, c.succ, c.prob, c.reward[:, :, None], np.array([c.gamma]), values,
                            policy[:, None].copy(), states, np.ones(1, dtype=bool))
    expect = policy_values(mdp, policy, states)
    magnitude = -policy_values(mdp, policy, states, -np.abs(c.reward))
    inside = np.zeros(c.n_states, dtype=bool)
    inside[states] = True
    _, block_ptr = structured.policy_blocks(c.indptr, c.succ, policy[:, None], 0, inside, states, c.n_actions)
    dense = np.diff(block_ptr).max(initial=0) <= dense_max
    bound = 1e-12 * magnitude + (0.0 if dense else 1e-15 * magnitude.max() ** 2)
    assert np.all(np.abs(values[:, 0] - expect) <= bound)


def test_one_large_block_and_its_upstream() -> None:
    """An open 12 x 12 room with slip everywhere: circling policies make blocks of many states."""
    maze = Maze(np.zeros((12, 12), dtype=np.int8), (0, 0), (11, 11))
    mdp = GridMDP(maze, RewardPolicy(goal=0.0), Dynamics(slip={"free": 0.3}), 0.99)
    policy = np.where(np.arange(mdp.n_states) % 12 < 11, 1, 2)  # east, then south at the east wall
    policy[np.arange(mdp.n_states) % 24 == 0] = 0
    states = np.flatnonzero(~mdp.compact().terminal)
    for dense_max in (4, 512):
        values = np.zeros((mdp.n_states, 1))
        with pytest.MonkeyPatch.context() as mp:
            mp.setattr(structured, "DENSE_MAX", dense_max)
            c = mdp.compact()
            structured.evaluate(c.indptr, c.succ, c.prob, c.reward[:, :, None], np.array([c.gamma]), values,
                                policy[:, None].copy(), states, np.ones(1, dtype=bool))
        np.testing.assert_allclose(values[:, 0], policy_values(mdp, policy, states), rtol=1e-10, atol=1e-10)


@settings(max_examples=40, deadline=None)
@given(grid_mdps(max_side=8, gammas=(0.9, 0.99, 1.0)), st.booleans())
def test_policy_iteration_is_exact_and_greedy(mdp: GridMDP, few: bool) -> None:
    """Exact PI's values are its policy's exact values, and the policy is greedy within theta; with
    ``few``, every improvement counts as few changes (greedy propagation upstream, then re-evaluation
    upstream only, each on its subsystem), as in the late steps on large mazes."""
    with pytest.MonkeyPatch.context() as mp:
        if few:
            mp.setattr(loops, "FEW", 0)
            mp.setattr(structured, "SUBSET", 0)
        sol = PolicyIteration(evaluation="exact", order="goal", theta=1e-9).solve(mdp)
    assert sol.converged
    live = sol.policy >= 0
    states = np.flatnonzero(live)
    if states.size == 0:
        return
    expect = policy_values(mdp, np.where(live, sol.policy, 0), states)
    np.testing.assert_allclose(sol.values[states], expect[states], rtol=1e-9, atol=1e-9)
    q = q_values(mdp.compact(), np.where(np.isfinite(sol.values), sol.values, -1e30))  # -inf: never chosen
    assert np.max(q[states].max(axis=1) - sol.values[states]) < 1e-9
