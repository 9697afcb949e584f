"""Strong components and block-exact evaluation: compiled and numpy twin, against
scipy.sparse.csgraph's strong components, numpy's dense solve, and each other."""

from __future__ import annotations

from types import ModuleType

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.sparse.csgraph import connected_components
from tests.solve.strategies import grid_mdps

from mazeplan import GridMDP
from mazeplan._kernels import blocks, blocks_np
from mazeplan.solve._engine import columns as cl
from mazeplan.solve._engine.prepare import prepare

from .inputs import pair

SETTINGS = settings(max_examples=40, deadline=None)


def _problem(mdp: GridMDP, seed: int):  # type: ignore[no-untyped-def]
    """A random policy (proper on the evaluated states at gamma = 1), those states, and start values."""
    c = mdp.compact()
    prep = prepare(c, "goal")
    policy = np.random.default_rng(seed).integers(0, c.n_actions, size=c.n_states)
    if c.gamma < 1.0:
        states = np.flatnonzero(~c.terminal).astype(np.int64)
    else:
        policy, states = cl.proper_start(prep, policy), prep.active
    values = np.where(prep.unreachable & (c.gamma == 1.0), -np.inf, 0.0)[:, None]
    return c, policy[:, None].astype(np.int64), states, values


def _tarjan(impl, c, policy, states, values, dense_max):  # type: ignore[no-untyped-def]
    inside = np.zeros(c.n_states, dtype=bool)
    inside[states] = True
    n = max(dense_max, 1)
    return impl.tarjan(c.indptr, c.succ, c.prob, c.reward[:, :, None], np.array([c.gamma]), values, policy, 0,
                       np.zeros(1, bool), inside, states, c.n_actions, dense_max, blocks_np.state_ids(c.n_states,
                       c.n_states), np.empty((n, n)), np.empty((2, n)), np.empty((2, n), dtype=np.int64))


@pytest.mark.parametrize("impl", pair("blocks"))
@SETTINGS
@given(mdp=grid_mdps(), seed=st.integers(0, 99))
def test_components_match_scipy_and_are_topological(impl: ModuleType, mdp: GridMDP, seed: int) -> None:
    """Of the whole graph (every row) and of a policy's graph: scipy's strong components, numbered so
    that every edge goes to the same or a smaller id."""
    c, policy, states, values = _problem(mdp, seed)
    n = c.n_states
    mask = np.zeros(n, dtype=bool)
    mask[states] = True
    rows = c.outcome_rows()
    src, dst = rows // c.n_actions, c.succ
    for by_policy in (False, True):
        if by_policy:
            comp, n_comp, first = _tarjan(impl, c, policy, states, values.copy(), 0)
            on = policy[src, 0] == rows % c.n_actions
        else:
            comp = impl.strong_components(c.indptr, c.succ, np.ones(n * c.n_actions, bool), mask, states,
                                          c.n_actions)
            on = np.ones(rows.size, dtype=bool)
        edge = on & mask[src] & mask[dst]
        g = sp.csr_matrix((np.ones(int(edge.sum())), (src[edge], dst[edge])), shape=(n, n))
        _, labels = connected_components(g, directed=True, connection="strong")
        same_ref = labels[states][:, None] == labels[states][None, :]
        same_ours = comp[states][:, None] == comp[states][None, :]
        assert (same_ref == same_ours).all()
        assert (comp[src[edge]] >= comp[dst[edge]]).all() and (comp[~mask] == -1).all()


@SETTINGS
@given(grid_mdps(gammas=(0.5, 0.95, 1.0)), st.sampled_from([1, 2, 3, 512]), st.integers(0, 999))
def test_tarjan_matches_the_twin(mdp: GridMDP, dense_max: int, seed: int) -> None:
    """The same component ids, the same first block left unevaluated, the same values."""
    c, policy, states, values = _problem(mdp, seed)
    v1, v2 = values.copy(), values.copy()
    comp1, n1, first1 = _tarjan(blocks, c, policy, states, v1, dense_max)
    comp2, n2, first2 = _tarjan(blocks_np, c, policy, states, v2, dense_max)
    assert (comp1 == comp2).all() and comp1.dtype == comp2.dtype and (n1, first1) == (n2, first2)
    np.testing.assert_allclose(v1, v2, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("impl", pair("blocks"))
@SETTINGS
@given(mdp=grid_mdps(gammas=(0.5, 0.95)), seed=st.integers(0, 99))
def test_blocks_evaluated_densely_are_exact(impl: ModuleType, mdp: GridMDP, seed: int) -> None:
    """Every block evaluated (dense_max 512): the values solve (I - gamma P_pi) v = r_pi (numpy's dense solve)."""
    c, policy, states, values = _problem(mdp, seed)
    _, n_comp, first = _tarjan(impl, c, policy, states, values, 512)
    assert first == n_comp
    pol = np.where(c.terminal, -1, policy[:, 0])
    p = c.policy_matrix(pol).toarray()
    r = np.where(c.terminal, 0.0, c.reward[np.arange(c.n_states), policy[:, 0]])
    exact = np.linalg.solve(np.eye(c.n_states) - c.gamma * p, r)
    np.testing.assert_allclose(values[states, 0], exact[states], rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("impl", pair("blocks"))
@SETTINGS
@given(mdp=grid_mdps(gammas=(0.5, 0.95, 1.0)), seed=st.integers(0, 99))
def test_block_system_is_the_policy_system(impl: ModuleType, mdp: GridMDP, seed: int) -> None:
    """The CSR system on a random state set equals (I - gamma P_BB, r_B + gamma P_B,out v_out) built densely."""
    c, policy, _, _ = _problem(mdp, seed)
    rng = np.random.default_rng(seed)
    values = rng.normal(size=(c.n_states, 1))
    block = np.flatnonzero(~c.terminal & (rng.random(c.n_states) < 0.7)).astype(np.int64)
    local = np.full(c.n_states, -1, dtype=np.int64)
    ptr, idx, data, rhs, exit_mass = impl.block_system(c.indptr, c.succ, c.prob, c.reward[:, :, None],
                                                       np.array([c.gamma]), values, policy, 0, block, local)
    assert (local == -1).all()
    got = sp.csr_matrix((data, idx, ptr), shape=(block.size, block.size)).toarray()
    p = c.policy_matrix(np.where(c.terminal, -1, policy[:, 0])).toarray()
    out = np.setdiff1d(np.arange(c.n_states), block)
    np.testing.assert_allclose(got, np.eye(block.size) - c.gamma * p[np.ix_(block, block)], atol=1e-12)
    want = c.reward[block, policy[block, 0]] + c.gamma * p[np.ix_(block, out)] @ values[out, 0]
    np.testing.assert_allclose(rhs, want, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(exit_mass, p[np.ix_(block, out)].sum(), atol=1e-12)


@SETTINGS
@given(grid_mdps(), st.integers(0, 99))
def test_block_system_matches_the_twin(mdp: GridMDP, seed: int) -> None:
    """Entry for entry, in the same order (the kept factorization scatters them by position)."""
    c, policy, states, _ = _problem(mdp, seed)
    values = np.random.default_rng(seed).normal(size=(c.n_states, 1))
    outs = [impl.block_system(c.indptr, c.succ, c.prob, c.reward[:, :, None], np.array([c.gamma]), values, policy,
                              0, states, np.full(c.n_states, -1, dtype=np.int64)) for impl in (blocks, blocks_np)]
    for a, b in zip(*outs):
        np.testing.assert_array_equal(a, b)
    assert outs[0][1].dtype == outs[1][1].dtype


@SETTINGS
@given(mdp=grid_mdps(), seed=st.integers(0, 99))
def test_policy_subsystem_matches_the_twin_and_keeps_the_values(mdp: GridMDP, seed: int) -> None:
    """Compiled and twin build the same arrays; evaluating the subsystem with state n held at 0 gives the
    values of a dense solve on the chosen states with the others fixed."""
    c, policy, states, values = _problem(mdp, seed)
    rng = np.random.default_rng(seed)
    values = np.where(np.isfinite(values), rng.normal(size=values.shape), values)
    chosen = np.sort(rng.choice(states, size=min(states.size, int(rng.integers(0, 12))), replace=False))
    chosen = chosen.astype(np.int64)
    args = (c.indptr, c.succ, c.prob, c.reward[:, :, None], np.array([c.gamma]), values, policy, 0, chosen)
    got = [impl.policy_subsystem(*args) for impl in (blocks, blocks_np)]
    for a, b in zip(*got):
        assert a.dtype == b.dtype and a.tolist() == b.tolist()
    ptr, idx, p, r = got[0]
    n = chosen.size
    if c.gamma >= 1.0 or n == 0:
        return
    dense = np.zeros((n + 1, n + 1))
    np.add.at(dense, (np.repeat(np.arange(n + 1), np.diff(ptr)), idx), p)
    x = np.linalg.solve(np.eye(n) - c.gamma * dense[:n, :n], r[:n])
    want = values[:, 0].copy()
    rows = chosen * c.n_actions + policy[chosen, 0]
    full = np.zeros((c.n_states, c.n_states))
    for i, row in enumerate(rows):
        np.add.at(full[i], c.succ[c.indptr[row]:c.indptr[row + 1]], c.prob[c.indptr[row]:c.indptr[row + 1]])
    inside = full[:n][:, chosen]
    fixed = np.where(np.isin(np.arange(c.n_states), chosen), 0.0, np.where(np.isfinite(want), want, 0.0))
    rhs = c.reward[chosen, policy[chosen, 0]] + c.gamma * full[:n] @ fixed
    np.testing.assert_allclose(x, np.linalg.solve(np.eye(n) - c.gamma * inside, rhs), rtol=1e-9, atol=1e-9)
