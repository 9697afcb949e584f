"""Compiled kernels against their numpy twins and against exact evaluation, on generated mazes."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.sparse.csgraph import connected_components, dijkstra

from mazeplan import GridMDP, PolicyIteration, evaluate_policy
from mazeplan.solve._engine.prepare import prepare
from mazeplan.solve._engine.reachability import analyse
from mazeplan.solve._kernels import bellman, blocks, reference

from .strategies import grid_mdps

SETTINGS = settings(max_examples=40, deadline=None)


def _columns(mdp: GridMDP, k: int, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    c = mdp.compact()
    rng = np.random.default_rng(seed)
    reward = np.stack([c.reward * rng.uniform(0.5, 2.0) for _ in range(k)], axis=2)
    reward[c.terminal] = 0.0
    gamma = np.full(k, c.gamma)
    values = rng.normal(size=(c.n_states, k)) * 5
    values[c.terminal] = 0.0
    policy = rng.integers(0, c.n_actions, size=(c.n_states, k))
    return reward, gamma, values, policy


@SETTINGS
@given(grid_mdps(gammas=(0.5, 0.9, 0.99)), st.integers(1, 3), st.booleans(), st.booleans(), st.integers(0, 99))
def test_sweeps_match_the_numpy_twin(mdp: GridMDP, k: int, greedy: bool, solved: bool, seed: int) -> None:
    c = mdp.compact()
    reward, gamma, values, policy = _columns(mdp, k, seed)
    prep = prepare(c, "goal")
    live = np.ones(k, dtype=bool)
    live[-1] = k == 1 or bool(seed % 2)
    outs = []
    for impl in (bellman, reference):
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


@SETTINGS
@given(grid_mdps(), st.integers(1, 3), st.integers(0, 99))
def test_improvement_matches_the_numpy_twin(mdp: GridMDP, k: int, seed: int) -> None:
    c = mdp.compact()
    reward, gamma, values, policy = _columns(mdp, k, seed)
    live = np.ones(k, dtype=bool)
    order = np.flatnonzero(~c.terminal)
    results = []
    for impl in (bellman, reference):
        pol = policy.copy()
        changed = np.zeros(k, dtype=np.int64)
        residual = np.zeros(k)
        impl.improve(c.indptr, c.succ, c.prob, reward, gamma, values, pol, order, 1e-9, np.inf, live, changed, residual)
        results.append((pol, changed, residual))
    assert (results[0][0] == results[1][0]).all()
    assert (results[0][1] == results[1][1]).all()
    np.testing.assert_allclose(results[0][2], results[1][2], rtol=1e-12, atol=1e-12)


@SETTINGS
@given(grid_mdps(gammas=(0.5, 0.9, 0.99)), st.integers(0, 99))
def test_chain_evaluation_is_exact(mdp: GridMDP, seed: int) -> None:
    """One pass over a deterministic policy's graph equals the dense linear solve, cycles included."""
    det = GridMDP(mdp.maze, mdp.rewards, type(mdp.dynamics).deterministic(mdp.dynamics.connectivity), mdp.gamma)
    c = det.compact()
    reward, gamma, _, policy = _columns(det, 2, seed)
    active = np.flatnonzero(~c.terminal)
    live = np.ones(2, dtype=bool)
    v1 = np.zeros((c.n_states, 2))
    v2 = np.zeros((c.n_states, 2))
    bellman.evaluate_chain(c.indptr, c.succ, reward, gamma, policy, v1, active, live)
    reference.evaluate_chain(c.indptr, c.succ, reward, gamma, policy, v2, active, live)
    np.testing.assert_allclose(v1, v2, rtol=1e-9, atol=1e-8)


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


@SETTINGS
@given(grid_mdps())
def test_dijkstra_and_components_match_scipy(mdp: GridMDP) -> None:
    c = mdp.compact()
    reach = analyse(c)
    rows = c.outcome_rows()
    cost = np.maximum(-c.reward.ravel(), 0.0) + 1e-9
    n = c.n_states
    # scipy on the first pass (every non-terminal row): min over duplicate edges
    keep = ~c.terminal[rows // c.n_actions]
    src, dst, w = c.succ[keep], rows[keep] // c.n_actions, cost[rows[keep]]
    best: dict[tuple[int, int], float] = {}
    for a, b, x in zip(src.tolist(), dst.tolist(), w.tolist()):
        best[(a, b)] = min(best.get((a, b), np.inf), x)
    goal = int(np.flatnonzero(c.terminal)[0])
    if best:
        keys = np.array(list(best))
        graph = sp.csr_matrix((list(best.values()), (keys[:, 0], keys[:, 1])), shape=(n, n))
        ref = dijkstra(graph, directed=True, indices=goal)
    else:
        ref = np.full(n, np.inf)
        ref[goal] = 0.0
    assert (np.isfinite(ref) == reach.reaches).all()
    if (reach.proper == reach.reaches).all():
        np.testing.assert_allclose(reach.distance[reach.reaches], ref[reach.reaches], rtol=1e-9, atol=1e-9)
    # components: same partition as scipy's strong components on the active states
    prep = prepare(c, "goal")
    mask = np.zeros(n, dtype=bool)
    mask[prep.active] = True
    e_src, e_dst = rows // c.n_actions, c.succ
    inside = mask[e_src] & mask[e_dst]
    g2 = sp.csr_matrix((np.ones(int(inside.sum())), (e_src[inside], e_dst[inside])), shape=(n, n))
    _, labels = connected_components(g2, directed=True, connection="strong")
    comp = blocks.strong_components(c.indptr, c.succ, np.ones(n * c.n_actions, bool), mask, prep.active, c.n_actions)
    for s in prep.active:
        same_ref = labels[prep.active] == labels[s]
        same_ours = comp[prep.active] == comp[s]
        assert (same_ref == same_ours).all()
    # topological: every edge goes to the same or an earlier (smaller id) component
    assert (comp[e_src[inside]] >= comp[e_dst[inside]]).all()


@SETTINGS
@given(grid_mdps(gammas=(0.9, 1.0)), st.integers(0, 99))
def test_replanning_searches_match_the_numpy_twins(mdp: GridMDP, seed: int) -> None:
    """upstream / touching / certify (mazeplan.solve._kernels.local) on a solved maze's grid store, with a few
    cells' values perturbed as a change would."""
    from mazeplan.solve._engine.gridstore import GridStore
    from mazeplan.solve._kernels import local

    sol = PolicyIteration.fast().solve(mdp)
    s = GridStore(mdp, sol)
    rng = np.random.default_rng(seed)
    live = np.flatnonzero(s.inside)
    if live.size == 0:
        return
    seeds = np.unique(rng.choice(live, size=min(3, live.size)))
    args = (s.succ, s.prob, s.width, s.n_actions, s.shape[1])
    up = local.upstream(*args, s.policy[:, 0], s.inside, s.improper, seeds, s.mark)
    np.testing.assert_array_equal(up, reference.upstream(*args, s.policy[:, 0], s.inside, s.improper, seeds, s.mark))
    np.testing.assert_array_equal(local.touching(*args, s.inside, up, s.mark),
                                  reference.touching(*args, s.inside, up, s.mark))
    assert not s.mark.any()  # the scratch is left clean
    values = s.values.copy()
    values[seeds] -= rng.uniform(0, 3, size=(seeds.size, 1)) * (seeds % 2)[:, None]  # some seeds changed
    found = []
    for kernel in (local, reference):
        in_region, policy = s.mark.copy(), s.policy.copy()
        in_region[up] = True
        kept = kernel.certify(s.succ, s.prob, s.reward[:, :, 0], s.gamma, s.width, s.n_actions, s.shape[1], values,
                              policy, up, in_region, s.improper, 1e-9, 5e-7)
        found.append(np.sort(kept))
        np.testing.assert_array_equal(in_region[up], ~np.isin(up, kept))
    np.testing.assert_array_equal(found[0], found[1])
