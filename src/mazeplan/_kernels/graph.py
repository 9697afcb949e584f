"""Compiled graph kernels over the compact MDP: Dijkstra to the terminal states, the goal-directed
policy, grouping states by component (numba, cached on disk; Tarjan's strongly connected
components are in :mod:`mazeplan._kernels.blocks`).

The tests compare them with scipy.sparse.csgraph (``dijkstra``, ``connected_components``).
Outcomes are listed per row ``s * A + a`` as in :class:`~mazeplan.mdp.compact.CompactMDP`;
every stored outcome has positive probability.
"""

from __future__ import annotations

import numpy as np

from mazeplan.jitcache import njit


@njit(cache=True)
def dijkstra_to_terminal(indptr, succ, row_reward, safe_row, terminal, n_actions, rev_row):  # type: ignore[no-untyped-def]
    """Shortest distance from each state to a terminal state along possible outcomes of safe rows.

    The distance of s is min over safe rows r of s and outcomes s' of r of ``cost(r) + d(s')``,
    ``cost(r) = max(-row_reward[r], 0) + 1e-9`` (positive, as Dijkstra needs)
    (optimistic: any outcome may happen). ``rev_row`` is scratch space of at least nnz entries.
    Returns (distance [S], inf where none; settled states in order of distance, terminals first
    [n_settled]).
    """
    n_states = terminal.shape[0]
    # reverse adjacency: successor -> rows that may lead to it
    rev_ptr = np.zeros(n_states + 1, dtype=np.int64)
    for r in range(safe_row.shape[0]):
        if safe_row[r]:
            for e in range(indptr[r], indptr[r + 1]):
                rev_ptr[succ[e] + 1] += 1
    for s in range(n_states):
        rev_ptr[s + 1] += rev_ptr[s]
    fill = rev_ptr[:-1].copy()
    for r in range(safe_row.shape[0]):
        if safe_row[r]:
            for e in range(indptr[r], indptr[r + 1]):
                t = succ[e]
                rev_row[fill[t]] = r
                fill[t] += 1
    dist = np.full(n_states, np.inf)
    heap = np.empty(n_states, dtype=np.int64)
    hpos = np.full(n_states, -1, dtype=np.int64)
    done = np.zeros(n_states, dtype=np.bool_)
    settled = np.empty(n_states, dtype=np.int64)
    size = 0
    for s in range(n_states):
        if terminal[s]:
            dist[s] = 0.0
            heap[size] = s
            hpos[s] = size
            size += 1
    n_settled = 0
    while size > 0:
        u = heap[0]
        size -= 1
        hpos[u] = -1
        if size > 0:
            last = heap[size]
            heap[0] = last
            hpos[last] = 0
            _sift_down(heap, hpos, dist, 0, size)
        done[u] = True
        settled[n_settled] = u
        n_settled += 1
        du = dist[u]
        for j in range(rev_ptr[u], rev_ptr[u + 1]):
            r = rev_row[j]
            v = r // n_actions
            if done[v]:
                continue
            nd = du + _cost(row_reward[r])
            if nd < dist[v]:
                dist[v] = nd
                if hpos[v] < 0:
                    heap[size] = v
                    hpos[v] = size
                    size += 1
                _sift_up(heap, hpos, dist, hpos[v])
    return dist, settled[:n_settled]


@njit(cache=True, inline="always")
def _cost(reward):  # type: ignore[no-untyped-def]
    return max(-reward, 0.0) + 1e-9


@njit(cache=True, inline="always")
def _sift_up(heap, hpos, dist, i):  # type: ignore[no-untyped-def]
    x = heap[i]
    while i > 0:
        parent = (i - 1) >> 1
        p = heap[parent]
        if dist[p] <= dist[x]:
            break
        heap[i] = p
        hpos[p] = i
        i = parent
    heap[i] = x
    hpos[x] = i


@njit(cache=True, inline="always")
def _sift_down(heap, hpos, dist, i, size):  # type: ignore[no-untyped-def]
    x = heap[i]
    while True:
        c = 2 * i + 1
        if c >= size:
            break
        if c + 1 < size and dist[heap[c + 1]] < dist[heap[c]]:
            c += 1
        if dist[heap[c]] >= dist[x]:
            break
        heap[i] = heap[c]
        hpos[heap[c]] = i
        i = c
    heap[i] = x
    hpos[x] = i


@njit(cache=True)
def drop_unsafe_rows(indptr, succ, proper, safe_row, n_actions):  # type: ignore[no-untyped-def]
    """Mark unsafe (in place) every row of a proper state with an outcome outside ``proper``, and
    every row of an improper state. Returns how many rows of proper states were dropped."""
    dropped = 0
    for r in range(safe_row.shape[0]):
        if not safe_row[r]:
            continue
        if not proper[r // n_actions]:
            safe_row[r] = False
            continue
        for e in range(indptr[r], indptr[r + 1]):
            if not proper[succ[e]]:
                safe_row[r] = False
                dropped += 1
                break
    return dropped


@njit(cache=True)
def descending_policy(indptr, succ, prob, row_reward, safe_row, dist, terminal, n_actions):  # type: ignore[no-untyped-def]
    """For each state of finite distance: the safe action that may step strictly closer with the
    least ``cost(r) + expected distance`` (0 where there is none, -1 at terminal states)."""
    n_states = terminal.shape[0]
    policy = np.zeros(n_states, dtype=np.int64)
    for s in range(n_states):
        if terminal[s]:
            policy[s] = -1
            continue
        if not np.isfinite(dist[s]):
            continue
        best = np.inf
        for a in range(n_actions):
            r = s * n_actions + a
            if not safe_row[r]:
                continue
            descends = False
            expect = 0.0
            for e in range(indptr[r], indptr[r + 1]):
                d = dist[succ[e]]
                if d < dist[s]:
                    descends = True
                expect += prob[e] * (d if np.isfinite(d) else 0.0)
            score = _cost(row_reward[r]) + expect
            if descends and score < best:
                best = score
                policy[s] = a
    return policy


@njit(cache=True)
def group_by_component(comp, ranked):  # type: ignore[no-untyped-def]
    """States of ``ranked`` grouped by component id (ascending), keeping ``ranked`` order inside
    each group. Returns (order [n], block_ptr [n_comp + 1])."""
    n_comp = 0
    for i in range(ranked.shape[0]):
        if comp[ranked[i]] + 1 > n_comp:
            n_comp = comp[ranked[i]] + 1
    ptr = np.zeros(n_comp + 1, dtype=np.int64)
    for i in range(ranked.shape[0]):
        ptr[comp[ranked[i]] + 1] += 1
    for c in range(n_comp):
        ptr[c + 1] += ptr[c]
    fill = ptr[:-1].copy()
    order = np.empty(ranked.shape[0], dtype=np.int64)
    for i in range(ranked.shape[0]):
        c = comp[ranked[i]]
        order[fill[c]] = ranked[i]
        fill[c] += 1
    return order, ptr
