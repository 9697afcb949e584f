"""Exact evaluation by the policy's own blocks equals one sparse LU solve of the whole system."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from hypothesis import given, settings
from hypothesis import strategies as st

from mazeplan import Dynamics, GridMDP, Maze, PolicyIteration, RewardPolicy
from mazeplan.solve import columns as cl
from mazeplan.solve import structured
from mazeplan.solve._reference import q_values
from mazeplan.solve.problem import prepare

from .strategies import grid_mdps


def _superlu(mdp: GridMDP, policy: np.ndarray, states: np.ndarray) -> np.ndarray:
    """(I - gamma P_pi) v = r_pi on ``states`` (the rest 0), by SuperLU on the whole system."""
    c = mdp.compact()
    inside = np.zeros(c.n_states, dtype=bool)
    inside[states] = True
    p = c.policy_matrix(np.where(inside, policy, -1)).tocsr()[states][:, states]
    system = (sp.identity(states.size, format="csc") - c.discount * p).tocsc()
    out = np.zeros(c.n_states)
    out[states] = spla.splu(system).solve(c.reward[states, policy[states]])
    return out


def _policy(mdp: GridMDP, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """A random policy (proper on the evaluated states at gamma = 1) and the states to evaluate."""
    prep = prepare(mdp.compact(), "goal")
    rng = np.random.default_rng(seed)
    policy = rng.integers(0, mdp.n_actions, size=mdp.n_states)
    if mdp.gamma < 1.0:
        return policy, np.flatnonzero(~prep.mdp.terminal)
    return cl.proper_start(prep, policy), prep.active


@settings(max_examples=60, deadline=None)
@given(grid_mdps(max_side=9, gammas=(0.5, 0.95, 1.0)), st.sampled_from([1, 2, 3, 8, 512]), st.integers(0, 999))
def test_blocks_equal_superlu(mdp: GridMDP, dense_max: int, seed: int) -> None:
    """Blocks of every size: dense_max 1 sends every block of two or more states (with everything
    upstream of it) to the sparse solve, 512 solves every block of these mazes densely."""
    policy, states = _policy(mdp, seed)
    c = mdp.compact()
    values = np.zeros((c.n_states, 1))
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(structured, "DENSE_MAX", dense_max)
        structured.evaluate(c.indptr, c.succ, c.prob, c.reward[:, :, None], np.array([c.discount]), values,
                            policy[:, None].copy(), states, np.ones(1, dtype=bool))
    expect = _superlu(mdp, policy, states)
    np.testing.assert_allclose(values[:, 0], expect, rtol=1e-9, atol=1e-9)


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
            structured.evaluate(c.indptr, c.succ, c.prob, c.reward[:, :, None], np.array([c.discount]), values,
                                policy[:, None].copy(), states, np.ones(1, dtype=bool))
        np.testing.assert_allclose(values[:, 0], _superlu(mdp, policy, states), rtol=1e-10, atol=1e-10)


@settings(max_examples=40, deadline=None)
@given(grid_mdps(max_side=8, gammas=(0.9, 0.99, 1.0)))
def test_policy_iteration_is_exact_and_greedy(mdp: GridMDP) -> None:
    """Exact PI's values are its policy's SuperLU values, and the policy is greedy within theta."""
    sol = PolicyIteration(evaluation="exact", order="goal", theta=1e-9).solve(mdp)
    assert sol.converged
    live = sol.policy >= 0
    states = np.flatnonzero(live)
    if states.size == 0:
        return
    expect = _superlu(mdp, np.where(live, sol.policy, 0), states)
    np.testing.assert_allclose(sol.values[states], expect[states], rtol=1e-9, atol=1e-9)
    q = q_values(mdp.compact(), np.where(np.isfinite(sol.values), sol.values, -1e30))  # -inf: never chosen
    assert np.max(q[states].max(axis=1) - sol.values[states]) < 1e-9
