"""The replanning searches (upstream, upstream_kept, touching, certify of :mod:`mazeplan._kernels.local`): compiled and
numpy twin, on a solved maze's grid store with a few cells' values perturbed as a change would, against plain
edge relaxation over every row and a sweep to the fixed point (independent of both) and each other."""

from __future__ import annotations

from types import ModuleType

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from tests.solve.strategies import grid_mdps

from mazeplan import GridMDP, PolicyIteration
from mazeplan._kernels import local, local_np
from mazeplan.replanning._store import GridStore

from .inputs import pair

SETTINGS = settings(max_examples=40, deadline=None)


def _edges(succ, prob, width, n_actions, rows):  # type: ignore[no-untyped-def]
    """(row's cell, outcome cell) of every positive outcome of the rows ``rows`` (global row indices)."""
    slots = (rows[:, None] * width + np.arange(width)).ravel()
    keep = prob[slots] > 0
    return np.repeat(rows // n_actions, width)[keep], succ[slots][keep].astype(np.int64)


def _upstream(succ, prob, width, n_actions, policy, inside, loose, seeds):  # type: ignore[no-untyped-def]
    """Backward reachability from ``seeds`` over the policy rows of ``inside`` cells and every row of ``loose``
    ones, by repeated relaxation over all edges."""
    n, cells = inside.shape[0], np.arange(inside.shape[0])
    rows = np.concatenate([cells[inside] * n_actions + policy[inside],
                           (cells[loose][:, None] * n_actions + np.arange(n_actions)).ravel()])
    src, dst = _edges(succ, prob, width, n_actions, rows.astype(np.int64))
    reached = np.zeros(n, dtype=bool)
    reached[seeds] = True
    while True:
        new = reached[dst] & ~reached[src]
        if not new.any():
            return np.flatnonzero(reached)
        reached[src[new]] = True


def _touching(succ, prob, width, n_actions, inside, states):  # type: ignore[no-untyped-def]
    """The ``inside`` cells outside ``states`` with a positive outcome in them, over all edges."""
    rows = (np.flatnonzero(inside)[:, None] * n_actions + np.arange(n_actions)).ravel()
    src, dst = _edges(succ, prob, width, n_actions, rows)
    member = np.zeros(inside.shape[0], dtype=bool)
    member[states] = True
    return np.unique(src[member[dst] & ~member[src]])


def _certify(succ, prob, reward, gamma, width, n_actions, values, policy, region, in_region, loose,  # type: ignore[no-untyped-def]
             tie_tol, tie_cap):
    """Sweeps over the region until no state is added (the set is the least fixed point, so it is the kernels'
    whatever the order; the actions may differ among those that qualify). Returns the states ascending."""
    out = []
    while True:
        added = False
        for s in region[in_region[region] & ~loose[region]]:
            margin = min(tie_tol * max(1.0, abs(values[s, 0])), tie_cap)
            for a in [int(policy[s, 0])] + [b for b in range(n_actions) if b != policy[s, 0]]:
                slots = np.arange((s * n_actions + a) * width, (s * n_actions + a + 1) * width)
                slots = slots[prob[slots] > 0]
                t, p = succ[slots], prob[slots]
                other = t != s
                if in_region[t[other]].any() or 1.0 - gamma * p[~other].sum() <= 1e-12:
                    continue
                v = (reward[s, a] + gamma * np.dot(p[other], values[t[other], 0])) / (1.0 - gamma * p[~other].sum())
                if abs(v - values[s, 0]) <= margin:
                    in_region[s], policy[s, 0], added = False, a, True
                    out.append(s)
                    break
        if not added:
            return np.array(sorted(out), dtype=np.int64)


def _store(mdp: GridMDP, seed: int) -> tuple[GridStore, np.ndarray, np.ndarray] | None:
    """A solved maze's grid store, a few seed cells and values with some of the seeds perturbed."""
    s = GridStore(mdp, PolicyIteration.fast().solve(mdp))
    rng = np.random.default_rng(seed)
    live = np.flatnonzero(s.inside)
    if live.size == 0:
        return None
    seeds = np.unique(rng.choice(live, size=min(3, live.size)))
    values = s.values.copy()
    values[seeds] -= rng.uniform(0, 3, size=(seeds.size, 1)) * (seeds % 2)[:, None]  # some seeds changed
    return s, seeds, values


@pytest.mark.parametrize("impl", pair("local"))
@SETTINGS
@given(mdp=grid_mdps(gammas=(0.9, 1.0)), seed=st.integers(0, 99))
def test_searches_match_plain_relaxation(impl: ModuleType, mdp: GridMDP, seed: int) -> None:
    made = _store(mdp, seed)
    if made is None:
        return
    s, seeds, values = made
    args = (s.succ, s.prob, s.width, s.n_actions, s.shape[1])
    up = impl.upstream(*args, s.policy[:, 0], s.inside, s.improper, seeds, s.mark)
    np.testing.assert_array_equal(up, _upstream(s.succ, s.prob, s.width, s.n_actions, s.policy[:, 0], s.inside,
                                                s.improper, seeds))
    np.testing.assert_array_equal(impl.touching(*args, s.inside, up, s.mark),
                                  _touching(s.succ, s.prob, s.width, s.n_actions, s.inside, up))
    assert not s.mark.any()  # the scratch is left clean
    found = []
    for certify in (impl.certify, None):
        in_region, policy = s.mark.copy(), s.policy.copy()
        in_region[up] = True
        if certify is None:
            kept = _certify(s.succ, s.prob, s.reward[:, :, 0], s.gamma, s.width, s.n_actions, values, policy, up,
                            in_region, s.improper, 1e-9, 5e-7)
        else:
            kept = certify(*args[:2], s.reward[:, :, 0], s.gamma, *args[2:], values, policy, up, in_region,
                           s.improper, 1e-9, 5e-7)
        found.append(np.sort(kept))
        np.testing.assert_array_equal(in_region[up], ~np.isin(up, kept))
    np.testing.assert_array_equal(found[0], found[1])


@SETTINGS
@given(mdp=grid_mdps(gammas=(0.9, 1.0)), seed=st.integers(0, 99))
def test_twin_certifies_as_the_compiled_kernel(mdp: GridMDP, seed: int) -> None:
    """The same queue: the same states in the same order, given the same actions."""
    made = _store(mdp, seed)
    if made is None:
        return
    s, seeds, values = made
    up = local.upstream(s.succ, s.prob, s.width, s.n_actions, s.shape[1], s.policy[:, 0], s.inside, s.improper,
                        seeds, s.mark)
    out = []
    for impl in (local, local_np):
        in_region, policy = s.mark.copy(), s.policy.copy()
        in_region[up] = True
        kept = impl.certify(s.succ, s.prob, s.reward[:, :, 0], s.gamma, s.width, s.n_actions, s.shape[1], values,
                            policy, up, in_region, s.improper, 1e-9, 5e-7)
        out.append((kept.tolist(), policy[:, 0].tolist(), in_region.tolist()))
    assert out[0] == out[1]


@SETTINGS
@given(mdp=grid_mdps(gammas=(0.9, 1.0)))
def test_written_rows_are_the_models_rows(mdp: GridMDP) -> None:
    """Both twins write each passable cell's rows as the compact model's outcomes (then padding that stays put with
    probability 0), and a wall's rows stay put: checked against the model row by row."""
    m = mdp.compact()
    h, w = mdp.maze.shape
    cells_of = (mdp.cells[:, 0] * w + mdp.cells[:, 1]).astype(np.int64)
    walls = np.flatnonzero(~mdp.maze.passable.ravel()).astype(np.int64)
    width = int(np.diff(m.indptr).max())
    a = m.n_actions
    for impl in (local, local_np):
        succ, prob = np.full(h * w * a * width, -7, dtype=np.int64), np.full(h * w * a * width, np.nan)
        impl.clear_rows(walls, a, width, succ, prob)
        impl.write_rows(m.indptr, m.succ, m.prob, cells_of, np.arange(m.n_states, dtype=np.int64), a, width, succ,
                        prob)
        for s in range(m.n_states):
            for b in range(a):
                lo, hi = m.indptr[s * a + b], m.indptr[s * a + b + 1]
                base = (cells_of[s] * a + b) * width
                assert succ[base:base + hi - lo].tolist() == cells_of[m.succ[lo:hi]].tolist()
                assert prob[base:base + hi - lo].tolist() == m.prob[lo:hi].tolist()
                assert (succ[base + hi - lo:base + width] == cells_of[s]).all()
                assert (prob[base + hi - lo:base + width] == 0).all()
        for g in walls:
            rows = slice(g * a * width, (g + 1) * a * width)
            assert (succ[rows] == g).all() and not prob[rows].any()


@SETTINGS
@given(mdp=grid_mdps(gammas=(0.9, 1.0)), seed=st.integers(0, 99))
def test_upstream_kept_expands_only_the_states_that_cannot_keep_their_value(mdp: GridMDP, seed: int) -> None:
    """On a deterministic store, compiled and twin alike: only states upstream of the seeds (plain relaxation) are
    found or kept; each kept state's action keeps its value; and from every other state upstream, the policy with
    the kept actions meets no state found (so its value holds), checked by walking it."""
    made = _store(mdp, seed)
    if made is None or made[0].width != 1:
        return
    s, seeds, values = made
    plain = set(_upstream(s.succ, s.prob, s.width, s.n_actions, s.policy[:, 0], s.inside, s.improper,
                          seeds).tolist())
    out = []
    for impl in (local, local_np):
        choice = np.full(s.inside.size, -1, dtype=np.int64)
        found, kept = impl.upstream_kept(s.succ, s.reward[:, :, 0], s.gamma, s.n_actions, s.shape[1], values,
                                         s.policy, s.inside, s.improper, s.terminal, seeds, choice, 1e-9, 5e-7)
        out.append((found.tolist(), kept.tolist(), choice.tolist()))
    assert out[0] == out[1]
    found_list, kept_list, choice_list = out[0]
    choice = np.array(choice_list)
    assert set(found_list) | set(kept_list) <= plain and not set(found_list) & set(kept_list)
    assert set(seeds.tolist()) <= set(found_list) | set(kept_list)
    assert sorted(np.flatnonzero(choice >= 0).tolist()) == sorted(kept_list)
    policy = s.policy[:, 0].copy()
    policy[kept_list] = choice[kept_list]
    for c in kept_list:
        a, u = int(choice[c]), int(s.succ[c * s.n_actions + choice[c]])
        v = s.reward[c, a, 0] / (1 - s.gamma) if u == c else s.reward[c, a, 0] + s.gamma * values[u, 0]
        assert abs(v - values[c, 0]) <= min(1e-9 * max(1.0, abs(values[c, 0])), 5e-7)
    is_found = np.zeros(s.inside.size, dtype=bool)
    is_found[found_list] = True
    for x0 in plain - set(found_list):
        if s.improper[x0]:
            continue
        x, seen = x0, set()
        while not s.terminal[x] and x not in seen:
            assert not is_found[x] and not s.improper[x]
            seen.add(x)
            x = int(s.succ[x * s.n_actions + policy[x]])
