"""Reverse adjacency and searches backwards (incoming, upstream, touching, moves_to, prune, _collect):
compiled and numpy twin, against scipy.sparse.csgraph's breadth-first search, a plain fixed-point loop
and each other. They were tested only through solver results before."""

from __future__ import annotations

from types import ModuleType

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.sparse.csgraph import breadth_first_order, shortest_path
from tests.solve.strategies import grid_mdps

from mazeplan import GridMDP
from mazeplan._kernels import upstream, upstream_np

from .inputs import pair

SETTINGS = settings(max_examples=40, deadline=None)


def _incoming(impl, c):  # type: ignore[no-untyped-def]
    rows = np.empty(c.succ.shape[0], dtype=np.int32)
    ptr = np.zeros(c.n_states + 1, dtype=np.int32)
    impl.incoming(c.indptr, c.succ, rows, ptr)
    return ptr, rows


def _reached(graph: sp.csr_matrix, seeds: np.ndarray) -> np.ndarray:
    """States reached from ``seeds`` along ``graph``'s edges (scipy's breadth-first search from a super-source)."""
    n = graph.shape[0]
    link = sp.csr_matrix((np.ones(seeds.size), (np.zeros(seeds.size, int), seeds)), shape=(1, n))
    big = sp.vstack([sp.hstack([graph, sp.csr_matrix((n, 1))]), sp.hstack([link, sp.csr_matrix((1, 1))])]).tocsr()
    out = np.zeros(n + 1, dtype=bool)
    out[breadth_first_order(big, n, directed=True, return_predecessors=False)] = True
    return out[:n]


@pytest.mark.parametrize("impl", pair("upstream"))
@SETTINGS
@given(mdp=grid_mdps())
def test_incoming_lists_every_row_of_each_successor(impl: ModuleType, mdp: GridMDP) -> None:
    """Against a stable sort of the outcomes by successor (a row listing a state twice appears twice)."""
    c = mdp.compact()
    ptr, rows = _incoming(impl, c)
    want = c.outcome_rows()[np.argsort(c.succ, kind="stable")]
    assert rows.tolist() == want.tolist()
    assert ptr.tolist() == [0, *np.cumsum(np.bincount(c.succ, minlength=c.n_states)).tolist()]


@pytest.mark.parametrize("impl", pair("upstream"))
@SETTINGS
@given(mdp=grid_mdps(), seed=st.integers(0, 99))
def test_upstream_and_touching_match_scipy_searches(impl: ModuleType, mdp: GridMDP, seed: int) -> None:
    """``upstream``: the inside states whose policy graph leads to a changed one (scipy's breadth-first search
    on the reversed policy graph restricted to the inside states); ``touching``: the states with an outcome of
    any action in a set, or in it."""
    c = mdp.compact()
    in_ptr, in_rows = _incoming(impl, c)
    rng = np.random.default_rng(seed)
    policy = rng.integers(0, c.n_actions, size=(c.n_states, 2))
    inside = rng.random(c.n_states) < 0.8
    changed = rng.choice(c.n_states, size=min(3, c.n_states), replace=False).astype(np.int64)
    mark = np.zeros(c.n_states, dtype=bool)
    got = impl.upstream(in_ptr, in_rows, policy, 1, inside, changed, c.n_actions, mark)
    rows = c.outcome_rows()
    src, dst = rows // c.n_actions, c.succ
    on = (policy[src, 1] == rows % c.n_actions) & inside[src] & inside[dst]
    rev = sp.csr_matrix((np.ones(int(on.sum())), (dst[on], src[on])), shape=(c.n_states, c.n_states))
    seeds = changed[inside[changed]]
    want = np.flatnonzero(_reached(rev, seeds)) if seeds.size else np.zeros(0, int)
    assert got.tolist() == want.tolist() and not mark.any()
    near = impl.touching(in_ptr, in_rows, inside, changed, c.n_actions, mark)
    into = np.isin(dst, changed)
    want_near = np.union1d(changed, src[into])
    assert near.tolist() == want_near[inside[want_near]].tolist() and not mark.any()


@pytest.mark.parametrize("impl", pair("upstream"))
@SETTINGS
@given(mdp=grid_mdps())
def test_moves_to_is_scipy_unweighted_distance(impl: ModuleType, mdp: GridMDP) -> None:
    c = mdp.compact()
    in_ptr, in_rows = _incoming(impl, c)
    targets = np.flatnonzero(c.terminal).astype(np.int64)
    got = impl.moves_to(in_ptr, in_rows, targets, c.n_actions)
    rows = c.outcome_rows()
    g = sp.csr_matrix((np.ones(rows.size), (c.succ, rows // c.n_actions)), shape=(c.n_states, c.n_states))
    ref = shortest_path(g, directed=True, unweighted=True, indices=targets).min(axis=0, initial=np.inf)
    assert got.tolist() == np.where(np.isfinite(ref), ref, -1).astype(int).tolist()


@pytest.mark.parametrize("impl", pair("upstream"))
@SETTINGS
@given(mdp=grid_mdps(), seed=st.integers(0, 99))
def test_prune_keeps_the_largest_closed_set_of_rows(impl: ModuleType, mdp: GridMDP, seed: int) -> None:
    """Against the definition, iterated to its fixed point: drop rows with an outcome in a state without rows."""
    c = mdp.compact()
    in_ptr, in_rows = _incoming(impl, c)
    alive = np.random.default_rng(seed).random(c.n_states * c.n_actions) < 0.6
    want = alive.copy()
    rows = c.outcome_rows()
    while True:
        has = np.bincount(np.flatnonzero(want) // c.n_actions, minlength=c.n_states) > 0
        bad = np.zeros(want.size, dtype=bool)
        bad[rows[~has[c.succ]]] = True
        if not (want & bad).any():
            break
        want &= ~bad
    impl.prune(in_ptr, in_rows, alive, c.n_actions, c.n_states)
    assert (alive == want).all()


@SETTINGS
@given(st.lists(st.booleans(), max_size=200), st.randoms(use_true_random=False))
def test_collect_lists_and_clears_the_marks(marks: list[bool], rnd) -> None:  # type: ignore[no-untyped-def]
    """The compiled helper against numpy's ``flatnonzero``, the found states given in any order (sorted when
    few, else a scan of the marks; its twin is inline in the twin module's searches)."""
    mark = np.array(marks, dtype=bool)
    want = np.flatnonzero(mark)
    found = want.tolist()
    rnd.shuffle(found)
    got = upstream._collect(mark, np.array(found + [0], dtype=np.int64), want.size)
    assert got.tolist() == want.tolist() and not mark.any()


@SETTINGS
@given(grid_mdps(), st.integers(0, 99))
def test_searches_match_the_twin(mdp: GridMDP, seed: int) -> None:
    c = mdp.compact()
    ptr1, rows1 = _incoming(upstream, c)
    ptr2, rows2 = _incoming(upstream_np, c)
    np.testing.assert_array_equal(ptr1, ptr2)
    np.testing.assert_array_equal(rows1, rows2)
    rng = np.random.default_rng(seed)
    policy = rng.integers(0, c.n_actions, size=(c.n_states, 1))
    inside = rng.random(c.n_states) < 0.9
    changed = rng.choice(c.n_states, size=min(2, c.n_states), replace=False).astype(np.int64)
    mark = np.zeros(c.n_states, dtype=bool)
    for name, args in (("upstream", (policy, 0, inside, changed, c.n_actions, mark)),
                       ("touching", (inside, changed, c.n_actions, mark)),
                       ("moves_to", (changed, c.n_actions))):
        a = getattr(upstream, name)(ptr1, rows1, *args)
        b = getattr(upstream_np, name)(ptr1, rows1, *args)
        assert a.tolist() == b.tolist() and a.dtype == b.dtype, name


@SETTINGS
@given(grid_mdps(gammas=(0.9, 0.99)), st.integers(0, 99), st.integers(1, 400))
def test_propagate_matches_the_twin(mdp: GridMDP, seed: int, budget: int) -> None:
    """The same worklist: the same values, policy and changed states, for any budget, from a policy's values."""
    from mazeplan import PolicyIteration, evaluate_policy

    c = mdp.compact()
    rng = np.random.default_rng(seed)
    good = PolicyIteration.fast().solve(mdp).policy
    policy = np.where(rng.random(c.n_states) < 0.3, rng.integers(0, c.n_actions, size=c.n_states), good)
    policy = np.where(c.terminal, 0, np.maximum(policy, 0)).astype(np.int64)
    start = np.asarray(evaluate_policy(mdp, np.where(c.terminal, -1, policy)), dtype=float)
    inside = ~c.terminal
    seeds = np.unique(rng.choice(np.flatnonzero(inside), size=min(4, int(inside.sum())))) if inside.any() \
        else np.zeros(0, dtype=np.int64)
    in_ptr, in_rows = _incoming(upstream, c)
    out = []
    for impl in (upstream, upstream_np):
        values, pol = start[:, None].copy(), policy[:, None].copy()
        queued, mark = np.zeros(c.n_states, bool), np.zeros(c.n_states, bool)
        changed = impl.propagate(c.indptr, c.succ, c.prob, c.reward[:, :, None], np.array([c.gamma]), values, pol, 0,
                                 in_ptr, in_rows, inside, seeds.astype(np.int64), 1e-9, 5e-7, 1e-10, budget, queued,
                                 mark)
        assert not queued.any() and not mark.any()
        out.append((changed.tolist(), pol[:, 0].tolist(), values[:, 0].tolist()))
    assert out[0] == out[1]
