"""Graph kernels (Dijkstra, safe rows, the goal-directed policy, grouping): compiled and numpy twin,
against scipy.sparse.csgraph where it has the same algorithm, and against each other."""

from __future__ import annotations

from types import ModuleType

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.sparse.csgraph import dijkstra
from tests.solve.strategies import grid_mdps

from mazeplan import GridMDP
from mazeplan._kernels import graph, graph_np

from .inputs import pair

SETTINGS = settings(max_examples=40, deadline=None)


def _first_pass(c):  # type: ignore[no-untyped-def]
    safe_row = np.repeat(~c.terminal, c.n_actions)
    reward = c.reward.ravel()
    return reward, safe_row, np.empty(c.succ.shape[0], dtype=np.int32)


@pytest.mark.parametrize("impl", pair("graph"))
@SETTINGS
@given(mdp=grid_mdps())
def test_dijkstra_matches_scipy(impl: ModuleType, mdp: GridMDP) -> None:
    """The distance over possible outcomes equals scipy's Dijkstra on the reversed graph (min over duplicate
    edges); states are settled in order of distance, terminals first."""
    c = mdp.compact()
    reward, safe_row, scratch = _first_pass(c)
    dist, settled = impl.dijkstra_to_terminal(c.indptr, c.succ, reward, safe_row, c.terminal, c.n_actions, scratch)
    rows = c.outcome_rows()
    keep = safe_row[rows]
    cost = np.maximum(-reward, 0.0) + 1e-9
    best: dict[tuple[int, int], float] = {}
    for a, b, x in zip(c.succ[keep].tolist(), (rows[keep] // c.n_actions).tolist(), cost[rows[keep]].tolist()):
        best[(a, b)] = min(best.get((a, b), np.inf), x)
    n = c.n_states
    goals = np.flatnonzero(c.terminal)
    if best:
        keys = np.array(list(best))
        ref = dijkstra(sp.csr_matrix((list(best.values()), (keys[:, 0], keys[:, 1])), shape=(n, n)), directed=True,
                       indices=goals, min_only=True)
    else:
        ref = np.where(c.terminal, 0.0, np.inf)
    assert (np.isfinite(dist) == np.isfinite(ref)).all()
    fin = np.isfinite(ref)
    np.testing.assert_allclose(dist[fin], ref[fin], rtol=1e-12, atol=1e-12)
    assert sorted(settled.tolist()) == np.flatnonzero(fin).tolist()
    assert (np.diff(dist[settled]) >= 0).all() and c.terminal[settled[:goals.size]].all()


@SETTINGS
@given(grid_mdps(), st.integers(0, 99))
def test_safe_rows_and_descending_policy_match_the_twin(mdp: GridMDP, seed: int) -> None:
    c = mdp.compact()
    reward, _, scratch = _first_pass(c)
    rng = np.random.default_rng(seed)
    proper = rng.random(c.n_states) < 0.8
    outs = []
    for impl in (graph, graph_np):
        safe_row = np.repeat(~c.terminal, c.n_actions)
        dropped = impl.drop_unsafe_rows(c.indptr, c.succ, proper, safe_row, c.n_actions)
        dist, _ = impl.dijkstra_to_terminal(c.indptr, c.succ, reward, safe_row, c.terminal, c.n_actions, scratch)
        policy = impl.descending_policy(c.indptr, c.succ, c.prob, reward, safe_row, dist, c.terminal, c.n_actions)
        outs.append((dropped, safe_row, dist, policy))
    assert outs[0][0] == outs[1][0]
    np.testing.assert_array_equal(outs[0][1], outs[1][1])
    np.testing.assert_array_equal(outs[0][2], outs[1][2])
    np.testing.assert_array_equal(outs[0][3], outs[1][3])


@pytest.mark.parametrize("impl", pair("graph"))
@SETTINGS
@given(mdp=grid_mdps())
def test_descending_policy_steps_closer(impl: ModuleType, mdp: GridMDP) -> None:
    """Every state of finite distance gets a safe action with an outcome strictly closer to a terminal state."""
    c = mdp.compact()
    reward, safe_row, scratch = _first_pass(c)
    dist, _ = impl.dijkstra_to_terminal(c.indptr, c.succ, reward, safe_row, c.terminal, c.n_actions, scratch)
    policy = impl.descending_policy(c.indptr, c.succ, c.prob, reward, safe_row, dist, c.terminal, c.n_actions)
    assert (policy[c.terminal] == -1).all()
    for s in np.flatnonzero(np.isfinite(dist) & ~c.terminal):
        row = s * c.n_actions + policy[s]
        assert safe_row[row] and (dist[c.succ[c.indptr[row]:c.indptr[row + 1]]] < dist[s]).any()


@pytest.mark.parametrize("impl", pair("graph"))
@given(comp=st.lists(st.integers(0, 6), max_size=30), seed=st.integers(0, 99))
def test_grouping_is_a_stable_sort_by_component(impl: ModuleType, comp: list[int], seed: int) -> None:
    """Against Python's (stable) ``sorted``."""
    comp_arr = np.array(comp, dtype=np.int32)
    ranked = np.random.default_rng(seed).permutation(len(comp)).astype(np.int64)
    order, ptr = impl.group_by_component(comp_arr, ranked)
    want = sorted(ranked.tolist(), key=lambda s: comp[s])
    assert order.tolist() == want
    n_comp = max(comp, default=-1) + 1
    assert ptr.tolist() == [sum(c < b for c in comp) for b in range(n_comp + 1)]
