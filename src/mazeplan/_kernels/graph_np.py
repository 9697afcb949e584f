"""Numpy twins of :mod:`mazeplan._kernels.graph` (same arguments, same results; no numba).

Dijkstra is sequential: here with :mod:`heapq` over Python lists (milliseconds on a few thousand
states); the rest is vectorised.
"""

from __future__ import annotations

import heapq

import numpy as np


def _costs(row_reward: np.ndarray) -> np.ndarray:
    return np.maximum(-row_reward, 0.0) + 1e-9


def dijkstra_to_terminal(indptr, succ, row_reward, safe_row, terminal, n_actions, rev_row):  # type: ignore[no-untyped-def]
    """Twin of :func:`mazeplan._kernels.graph.dijkstra_to_terminal` (a binary heap with lazy deletion;
    ``rev_row`` is unused). States of equal distance may be settled in another order."""
    n_states = terminal.shape[0]
    rows = np.repeat(np.arange(safe_row.shape[0]), np.diff(indptr))
    keep = safe_row[rows]
    rows, targets = rows[keep], succ[keep]
    by = np.argsort(targets, kind="stable")
    rev = rows[by]
    ptr = np.concatenate(([0], np.cumsum(np.bincount(targets, minlength=n_states)))).tolist()
    src = (rev // n_actions).tolist()
    cost = _costs(row_reward)[rev].tolist()
    dist = [np.inf] * n_states
    done = [False] * n_states
    heap = [(0.0, s) for s in np.flatnonzero(terminal).tolist()]
    for _, s in heap:
        dist[s] = 0.0
    settled = []
    while heap:
        du, u = heapq.heappop(heap)
        if done[u]:
            continue
        done[u] = True
        settled.append(u)
        for j in range(ptr[u], ptr[u + 1]):
            v = src[j]
            if done[v]:
                continue
            nd = du + cost[j]
            if nd < dist[v]:
                dist[v] = nd
                heapq.heappush(heap, (nd, v))
    return np.array(dist), np.array(settled, dtype=np.int64)


def drop_unsafe_rows(indptr, succ, proper, safe_row, n_actions):  # type: ignore[no-untyped-def]
    """Twin of :func:`mazeplan._kernels.graph.drop_unsafe_rows`."""
    n_rows = safe_row.shape[0]
    owner = np.arange(n_rows) // n_actions
    outside = np.zeros(n_rows, dtype=bool)
    has = np.diff(indptr) > 0
    bad = (~proper[succ]).astype(np.int64)
    outside[has] = np.add.reduceat(bad, indptr[:-1][has]) > 0
    drop = safe_row & proper[owner] & outside
    safe_row &= proper[owner]
    safe_row &= ~drop
    return int(drop.sum())


def descending_policy(indptr, succ, prob, row_reward, safe_row, dist, terminal, n_actions):  # type: ignore[no-untyped-def]
    """Twin of :func:`mazeplan._kernels.graph.descending_policy`."""
    n_states = terminal.shape[0]
    n_rows = safe_row.shape[0]
    owner = np.arange(n_rows) // n_actions
    d = dist[succ]
    rows = np.repeat(np.arange(n_rows), np.diff(indptr))
    descends = np.zeros(n_rows, dtype=bool)
    expect = np.zeros(n_rows)
    np.logical_or.at(descends, rows, d < dist[owner[rows]])
    np.add.at(expect, rows, prob * np.where(np.isfinite(d), d, 0.0))
    score = np.where(safe_row & descends, _costs(row_reward) + expect, np.inf).reshape(n_states, n_actions)
    policy = np.where(np.isfinite(score.min(axis=1)), np.argmin(score, axis=1), 0).astype(np.int64)
    policy[~np.isfinite(dist)] = 0
    policy[terminal] = -1
    return policy


def group_by_component(comp, ranked):  # type: ignore[no-untyped-def]
    """Twin of :func:`mazeplan._kernels.graph.group_by_component` (a stable sort by component)."""
    c = comp[ranked].astype(np.int64)
    n_comp = int(c.max()) + 1 if c.size else 0
    ptr = np.concatenate(([0], np.cumsum(np.bincount(c, minlength=n_comp)))).astype(np.int64)
    return np.asarray(ranked, dtype=np.int64)[np.argsort(c, kind="stable")], ptr
