"""Bellman kernels: compiled against the numpy twin, both against exact evaluation (numpy's dense solve)."""

from __future__ import annotations

from types import ModuleType

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from tests.solve.strategies import grid_mdps

from mazeplan import GridMDP, PolicyIteration, evaluate_policy
from mazeplan._kernels import bellman, bellman_np
from mazeplan.solve._engine.prepare import prepare

from .inputs import columns, pair

SETTINGS = settings(max_examples=40, deadline=None)


@SETTINGS
@given(grid_mdps(gammas=(0.5, 0.9, 0.99)), st.integers(1, 3), st.booleans(), st.booleans(), st.integers(0, 99))
def test_sweeps_match_the_numpy_twin(mdp: GridMDP, k: int, greedy: bool, solved: bool, seed: int) -> None:
    """K = 1 runs the compiled single-column loop (``_sweep_one``), K > 1 the column loops."""
    c = mdp.compact()
    reward, gamma, values, policy = columns(mdp, k, seed)
    prep = prepare(c, "goal")
    live = np.ones(k, dtype=bool)
    live[-1] = k == 1 or bool(seed % 2)
    outs = []
    for impl in (bellman, bellman_np):
        v = values.copy()
        hist = np.zeros((6, k))
        backups = np.zeros(k, dtype=np.int64)
        sweeps = np.zeros(k, dtype=np.int64)
        ok = impl.sweep_blocks(c.indptr, c.succ, c.prob, reward, gamma, v, policy, greedy, *prep.blocks,
                               1e-9, 5, solved, live, hist, backups, sweeps)
        outs.append((v, hist, backups, sweeps, ok))
    (v1, h1, b1, s1, ok1), (v2, h2, b2, s2, ok2) = outs
    np.testing.assert_allclose(v1, v2, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(h1, h2, rtol=1e-9, atol=1e-9)
    assert (b1 == b2).all() and (s1 == s2).all() and (ok1 == ok2).all()


@pytest.mark.parametrize("impl", pair("bellman"))
@settings(max_examples=20, deadline=None)
@given(mdp=grid_mdps(gammas=(0.5, 0.9)), seed=st.integers(0, 99))
def test_sweeps_converge_to_the_dense_solve(impl: ModuleType, mdp: GridMDP, seed: int) -> None:
    """Policy-evaluation sweeps to a tight tolerance reach (I - gamma P_pi)^-1 r_pi (numpy's dense solve)."""
    c = mdp.compact()
    reward, gamma, _, policy = columns(mdp, 1, seed)
    active = np.flatnonzero(~c.terminal).astype(np.int64)
    v = np.zeros((c.n_states, 1))
    impl.sweep_blocks(c.indptr, c.succ, c.prob, reward, gamma, v, policy, False, active,
                      np.array([0, active.size], dtype=np.int64), 1e-12, 100_000, False, np.ones(1, bool),
                      np.zeros((2, 1)), np.zeros(1, np.int64), np.zeros(1, np.int64))
    p = c.policy_matrix(np.where(c.terminal, -1, policy[:, 0])).toarray()
    r = np.where(c.terminal, 0.0, reward[np.arange(c.n_states), policy[:, 0], 0])
    exact = np.linalg.solve(np.eye(c.n_states) - gamma[0] * p, r)
    np.testing.assert_allclose(v[:, 0], exact, rtol=1e-8, atol=1e-8)


@SETTINGS
@given(grid_mdps(), st.integers(1, 3), st.integers(0, 99))
def test_improvement_matches_the_numpy_twin(mdp: GridMDP, k: int, seed: int) -> None:
    c = mdp.compact()
    reward, gamma, values, policy = columns(mdp, k, seed)
    live = np.ones(k, dtype=bool)
    order = np.flatnonzero(~c.terminal)
    results = []
    for impl in (bellman, bellman_np):
        pol = policy.copy()
        changed = np.zeros(k, dtype=np.int64)
        residual = np.zeros(k)
        impl.improve(c.indptr, c.succ, c.prob, reward, gamma, values, pol, order, 1e-9, np.inf, live, changed, residual)
        results.append((pol, changed, residual))
    assert (results[0][0] == results[1][0]).all()
    assert (results[0][1] == results[1][1]).all()
    np.testing.assert_allclose(results[0][2], results[1][2], rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("impl", pair("bellman"))
@SETTINGS
@given(mdp=grid_mdps(), seed=st.integers(0, 99))
def test_improvement_is_greedy_on_q_values(impl: ModuleType, mdp: GridMDP, seed: int) -> None:
    """Against the plain formula Q = r + gamma P V (no tie margin: a best action, up to rounding)."""
    c = mdp.compact()
    _, _, values, policy = columns(mdp, 1, seed)
    order = np.flatnonzero(~c.terminal)
    changed, residual = np.zeros(1, np.int64), np.zeros(1)
    impl.improve(c.indptr, c.succ, c.prob, c.reward[:, :, None], np.array([c.gamma]), values, policy, order, 0.0,
                 0.0, np.ones(1, bool), changed, residual)
    q = bellman_np.q_values(c, values[:, 0])[order]
    best = q.max(axis=1)
    chosen = q[np.arange(order.size), policy[order, 0]]
    assert (chosen >= best - 1e-12 * np.maximum(1.0, np.abs(best))).all()  # up to the sum's rounding
    np.testing.assert_allclose(residual[0], np.abs(q.max(axis=1) - values[order, 0]).max(initial=0.0), rtol=1e-12)


@pytest.mark.parametrize("impl", pair("bellman"))
@SETTINGS
@given(mdp=grid_mdps(gammas=(0.5, 0.9, 0.99)), seed=st.integers(0, 99))
def test_chain_evaluation_is_exact(impl: ModuleType, mdp: GridMDP, seed: int) -> None:
    """One pass over a deterministic policy's graph equals numpy's dense linear solve, cycles included."""
    det = GridMDP(mdp.maze, mdp.rewards, type(mdp.dynamics).deterministic(mdp.dynamics.connectivity), mdp.gamma)
    c = det.compact()
    reward, gamma, _, policy = columns(det, 2, seed)
    active = np.flatnonzero(~c.terminal)
    v = np.zeros((c.n_states, 2))
    impl.evaluate_chain(c.indptr, c.succ, reward, gamma, policy, v, active, np.ones(2, dtype=bool))
    for k in range(2):
        p = c.policy_matrix(np.where(c.terminal, -1, policy[:, k])).toarray()
        r = np.where(c.terminal, 0.0, reward[np.arange(c.n_states), policy[:, k], k])
        np.testing.assert_allclose(v[:, k], np.linalg.solve(np.eye(c.n_states) - gamma[k] * p, r), rtol=1e-9,
                                   atol=1e-8)


@SETTINGS
@given(grid_mdps(gammas=(1.0,)), st.integers(0, 99))
def test_chain_evaluation_matches_the_twin_at_gamma_one(mdp: GridMDP, seed: int) -> None:
    """Cycles at gamma = 1 (-inf or +inf by the sign of their reward) and paths into them."""
    det = GridMDP(mdp.maze, mdp.rewards, type(mdp.dynamics).deterministic(mdp.dynamics.connectivity), 1.0)
    c = det.compact()
    reward, gamma, _, policy = columns(det, 2, seed)
    active = np.flatnonzero(~c.terminal)
    v1, v2 = np.zeros((c.n_states, 2)), np.zeros((c.n_states, 2))
    bellman.evaluate_chain(c.indptr, c.succ, reward, gamma, policy, v1, active, np.ones(2, dtype=bool))
    bellman_np.evaluate_chain(c.indptr, c.succ, reward, gamma, policy, v2, active, np.ones(2, dtype=bool))
    np.testing.assert_array_equal(v1, v2)


@SETTINGS
@given(grid_mdps(gammas=(1.0,)))
def test_chain_evaluation_matches_evaluate_policy_at_gamma_one(mdp: GridMDP) -> None:
    det = GridMDP(mdp.maze, mdp.rewards, type(mdp.dynamics).deterministic(mdp.dynamics.connectivity), 1.0)
    sol = PolicyIteration(evaluation="exact", order="goal").solve(det)
    live = sol.policy >= 0
    policy = np.where(live, sol.policy, 0)
    iterative = evaluate_policy(det, policy, method="iterative", theta=1e-12)
    exact = evaluate_policy(det, policy, method="exact")
    fin = np.isfinite(exact)
    assert (np.isfinite(iterative) == fin).all()
    np.testing.assert_allclose(exact[fin], sol.values[fin], atol=1e-7)
    np.testing.assert_allclose(iterative[fin], exact[fin], atol=1e-6)
