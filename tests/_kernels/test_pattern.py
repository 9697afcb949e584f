"""The kept factorization's sparsity pattern (union_pattern, scatter): compiled and numpy twin, against
scipy.sparse's own assembly and each other. They were tested only through solver results before."""

from __future__ import annotations

from types import ModuleType

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from tests.solve.strategies import grid_mdps

from mazeplan import GridMDP
from mazeplan._kernels import blocks_np, pattern, pattern_np

from .inputs import pair

SETTINGS = settings(max_examples=40, deadline=None)


def _states(mdp: GridMDP, seed: int):  # type: ignore[no-untyped-def]
    c = mdp.compact()
    states = np.flatnonzero(np.random.default_rng(seed).random(c.n_states) < 0.7).astype(np.int64)
    local = blocks_np.state_ids(c.n_states, c.n_states)
    local[states] = np.arange(states.size, dtype=local.dtype)
    return c, states, local


@pytest.mark.parametrize("impl", pair("pattern"))
@SETTINGS
@given(mdp=grid_mdps(), seed=st.integers(0, 99))
def test_union_pattern_holds_every_policy(impl: ModuleType, mdp: GridMDP, seed: int) -> None:
    """The diagonal and every outcome of every action inside the set, and nothing else (scipy's pattern of
    the dense union), and ``scatter`` puts any policy's rows where scipy's ``csr_matrix`` sums them."""
    c, states, local = _states(mdp, seed)
    rows, cols = impl.union_pattern(c.indptr, c.succ, states, local, c.n_actions)
    n = states.size
    union = np.eye(n, dtype=bool)
    for i, s in enumerate(states.tolist()):
        for e in range(c.indptr[s * c.n_actions], c.indptr[(s + 1) * c.n_actions]):
            if local[c.succ[e]] >= 0:
                union[i, local[c.succ[e]]] = True
    got = sp.csr_matrix((np.ones(rows.size), (rows, cols)), shape=(n, n))
    got.sum_duplicates()
    assert (got.toarray() > 0).tolist() == union.tolist()
    policy = np.random.default_rng(seed).integers(0, c.n_actions, size=c.n_states)
    ptr, idx, vals = [0], [], []
    for s in states.tolist():
        row = s * c.n_actions + policy[s]
        for e in range(c.indptr[row], c.indptr[row + 1]):
            if local[c.succ[e]] >= 0:
                idx.append(int(local[c.succ[e]]))
                vals.append(float(c.prob[e]))
        idx.append(len(ptr) - 1)
        vals.append(1.0)
        ptr.append(len(idx))
    data = np.zeros_like(got.data)
    impl.scatter(np.array(ptr), np.array(idx, dtype=np.int32), np.array(vals), got.indptr, got.indices, data)
    want = sp.csr_matrix((vals, idx, ptr), shape=(n, n)).toarray()
    np.testing.assert_allclose(sp.csr_matrix((data, got.indices, got.indptr), shape=(n, n)).toarray(), want,
                               atol=1e-15)


@SETTINGS
@given(grid_mdps(), st.integers(0, 99))
def test_union_pattern_matches_the_twin(mdp: GridMDP, seed: int) -> None:
    c, states, local = _states(mdp, seed)
    a = pattern.union_pattern(c.indptr, c.succ, states, local, c.n_actions)
    b = pattern_np.union_pattern(c.indptr, c.succ, states, local, c.n_actions)
    for x, y in zip(a, b):
        assert x.tolist() == y.tolist() and x.dtype == y.dtype
