"""Successive policies solved with a kept factorization (SuperLU, and Pardiso where installed)
equal the exact (rational) values; policy iteration through it stays exact and greedy."""

from __future__ import annotations

import importlib.util

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mazeplan import GridMDP, PolicyIteration
from mazeplan._kernels.bellman_np import q_values
from mazeplan.solve._engine import columns as cl
from mazeplan.solve._engine import structured
from mazeplan.solve._engine.factored import FactoredPolicies
from mazeplan.solve._engine.prepare import prepare

from ..exact import policy_values
from ..strategies import grid_mdps

KINDS = ["superlu", pytest.param("pardiso", marks=pytest.mark.skipif(importlib.util.find_spec("pypardiso") is None,
                                                                       reason="the pardiso extra is not installed"))]


def _start(mdp: GridMDP, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """A random policy (proper at gamma = 1) and the states it is solved on."""
    prep = prepare(mdp.compact(), "goal")
    policy = np.random.default_rng(seed).integers(0, mdp.n_actions, size=mdp.n_states)
    return (cl.proper_start(prep, policy) if mdp.gamma == 1.0 else policy), prep.active


@pytest.mark.parametrize("kind", KINDS)
@settings(max_examples=30, deadline=None)
@given(grid_mdps(max_side=8, gammas=(0.9, 0.99, 1.0)), st.integers(0, 999), st.sampled_from([0, 1, 3, 30]))
def test_successive_policies_equal_exact_values(kind: str, mdp: GridMDP, seed: int, changes: int) -> None:
    """A new factorization, then a policy differing in many rows (a factorization in the first one's order),
    then one differing in a few rows (a Woodbury update of it) or many."""
    policy, states = _start(mdp, seed)
    if states.size == 0:
        return
    c = mdp.compact()
    solver = FactoredPolicies(c.indptr, c.succ, c.prob, states, c.n_actions, kind=kind)
    rng = np.random.default_rng(seed + 1)
    for step, size in enumerate([0, 30, changes]):
        if step:
            moved = rng.choice(states, size=min(size, states.size), replace=False)
            policy = policy.copy()
            policy[moved] = rng.integers(0, c.n_actions, size=moved.size)
            if c.gamma == 1.0:
                policy = cl.proper_start(prepare(c, "goal"), policy)
        values = np.zeros((c.n_states, 1))
        values[states, 0] = solver.solve(c.reward[:, :, None], np.array([c.gamma]), values, policy[:, None], 0)
        expect = policy_values(mdp, policy, states)
        magnitude = -policy_values(mdp, policy, states, -np.abs(c.reward))
        # the factorizations' error is bounded by the condition number (see test_structured)
        assert np.all(np.abs(values[:, 0] - expect) <= 1e-11 * magnitude + 1e-15 * magnitude.max() ** 2)
    assert solver.factorizations + solver.updates == 3
    solver.close()


@pytest.mark.parametrize("kind", KINDS)
def test_woodbury_updates_carry_the_changes_since_the_last_factorization(kind: str) -> None:
    from mazeplan.bench.cases import Case

    mdp = Case(24, "slip", 0.99, 1e-8).mdp()
    c = mdp.compact()
    policy, states = _start(mdp, 0)
    solver = FactoredPolicies(c.indptr, c.succ, c.prob, states, c.n_actions, kind=kind)
    rng = np.random.default_rng(1)
    for _ in range(4):  # one row more each time: updates until the changes pass the limit
        values = np.zeros((c.n_states, 1))
        values[states, 0] = solver.solve(c.reward[:, :, None], np.array([c.gamma]), values, policy[:, None], 0)
        np.testing.assert_allclose(values[:, 0], policy_values(mdp, policy, states), rtol=1e-10, atol=1e-10)
        policy = policy.copy()
        s = rng.choice(states)
        policy[s] = (policy[s] + 1) % c.n_actions
    assert solver.factorizations == 1 + (solver.woodbury_max < 3)
    solver.close()


@settings(max_examples=30, deadline=None)
@given(grid_mdps(max_side=8, gammas=(0.9, 0.99, 1.0)))
def test_policy_iteration_through_kept_factorizations(mdp: GridMDP) -> None:
    """With every block of three or more states sent to the kept factorization: exact and greedy."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(structured, "DENSE_MAX", 2)
        sol = PolicyIteration.fast(theta=1e-9).solve(mdp)
    assert sol.converged
    states = np.flatnonzero(sol.policy >= 0)
    if states.size == 0:
        return
    expect = policy_values(mdp, np.where(sol.policy >= 0, sol.policy, 0), states)
    np.testing.assert_allclose(sol.values[states], expect[states], rtol=1e-9, atol=1e-9)
    q = q_values(mdp.compact(), np.where(np.isfinite(sol.values), sol.values, -1e30))
    assert np.max(q[states].max(axis=1) - sol.values[states]) < 1e-9
