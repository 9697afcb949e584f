"""Which states a change of action affects, and searches backwards from the goal (numba, cached on disk).

After a policy improvement only the states upstream of the changed ones (those whose policy
graph leads to a changed state) get new values, and only the states with an outcome among those
get new Q-values. Policy iteration re-evaluates and re-improves just these: after the first few
improvements they are a small part of the maze.
"""

from __future__ import annotations

import numpy as np

from mazeplan.jitcache import njit


@njit(cache=True, nogil=True)
def incoming(indptr, succ, rows, ptr):  # type: ignore[no-untyped-def]
    """Reverse adjacency: for each state t, the rows ``s * A + a`` with t among their outcomes
    (a row listing t twice appears twice), written to ``rows`` [nnz]; ``ptr`` [S + 1] (zeros
    on entry) gets the starts: the rows of t are ``rows[ptr[t]:ptr[t + 1]]``."""
    n_states = ptr.shape[0] - 1
    for e in range(succ.shape[0]):
        ptr[succ[e] + 1] += 1
    for s in range(n_states):
        ptr[s + 1] += ptr[s]
    fill = ptr[:-1].copy()
    for r in range(indptr.shape[0] - 1):
        for e in range(indptr[r], indptr[r + 1]):
            t = succ[e]
            rows[fill[t]] = r
            fill[t] += 1


@njit(cache=True, nogil=True)
def upstream(in_ptr, in_rows, policy, k, inside, changed, n_actions, mark):  # type: ignore[no-untyped-def]
    """The ``inside`` states whose policy graph (column ``k``) leads to a state of ``changed``,
    those included, in ascending order. ``mark`` is [S] bool scratch, all False (left so)."""
    queue = np.empty(inside.shape[0], dtype=np.int64)
    n = 0
    for i in range(changed.shape[0]):
        n = _add(changed[i], inside, mark, queue, n)
    head = 0
    while head < n:
        t = queue[head]
        head += 1
        for j in range(in_ptr[t], in_ptr[t + 1]):
            r = in_rows[j]
            s = r // n_actions
            if policy[s, k] == r - s * n_actions:
                n = _add(s, inside, mark, queue, n)
    return _collect(mark, n)


@njit(cache=True, nogil=True)
def touching(in_ptr, in_rows, inside, states, n_actions, mark):  # type: ignore[no-untyped-def]
    """The ``inside`` states that are in ``states`` or have an outcome (of any action) in it, in
    ascending order: those whose Q-values change when the values of ``states`` do. ``mark`` as
    for :func:`upstream`."""
    found = np.empty(inside.shape[0], dtype=np.int64)
    n = 0
    for i in range(states.shape[0]):
        t = states[i]
        n = _add(t, inside, mark, found, n)
        for j in range(in_ptr[t], in_ptr[t + 1]):
            n = _add(in_rows[j] // n_actions, inside, mark, found, n)
    return _collect(mark, n)


@njit(cache=True, inline="always")
def _add(s, inside, mark, found, n):  # type: ignore[no-untyped-def]
    """Append ``s`` to ``found[:n]`` if it is inside and unmarked; returns the new count."""
    if inside[s] and not mark[s]:
        mark[s] = True
        found[n] = s
        return n + 1
    return n


@njit(cache=True, nogil=True)
def _collect(mark, n):  # type: ignore[no-untyped-def]
    """The ``n`` marked states in ascending order, unmarked (a scan: cheaper than sorting)."""
    out = np.empty(n, dtype=np.int64)
    j = 0
    for s in range(mark.shape[0]):
        if mark[s]:
            mark[s] = False
            out[j] = s
            j += 1
    return out


@njit(cache=True, nogil=True)
def moves_to(in_ptr, in_rows, targets, n_actions):  # type: ignore[no-untyped-def]
    """Fewest moves from each state to one of ``targets`` along outcomes of any action (a
    breadth-first search backwards), -1 where there is none.  # [S] int64"""
    n_states = in_ptr.shape[0] - 1
    dist = np.full(n_states, -1, dtype=np.int64)
    queue = np.empty(n_states, dtype=np.int64)
    n = 0
    for i in range(targets.shape[0]):
        if dist[targets[i]] < 0:
            dist[targets[i]] = 0
            queue[n] = targets[i]
            n += 1
    head = 0
    while head < n:
        t = queue[head]
        head += 1
        for j in range(in_ptr[t], in_ptr[t + 1]):
            s = in_rows[j] // n_actions
            if dist[s] < 0:
                dist[s] = dist[t] + 1
                queue[n] = s
                n += 1
    return dist


@njit(cache=True)
def prune(in_ptr, in_rows, alive, n_actions, n_states):  # type: ignore[no-untyped-def]
    """Keep (in place) the largest set of ``alive`` rows whose states each keep a row and whose
    outcomes all lie in those states: the rows a policy can follow forever. Worklist over the
    reverse adjacency (``in_ptr``, ``in_rows``: see :func:`mazeplan.solve._engine.reachability.incoming`), O(nnz)."""
    kept = np.zeros(n_states, dtype=np.int64)  # alive rows per state
    for r in range(alive.shape[0]):
        if alive[r]:
            kept[r // n_actions] += 1
    queue = np.empty(n_states, dtype=np.int64)
    gone = np.zeros(n_states, dtype=np.bool_)
    size = 0
    for s in range(n_states):
        if kept[s] == 0:
            gone[s] = True
            queue[size] = s
            size += 1
    head = 0
    while head < size:
        s = queue[head]
        head += 1
        for k in range(in_ptr[s], in_ptr[s + 1]):
            r = in_rows[k]
            if alive[r]:
                alive[r] = False
                p = r // n_actions
                kept[p] -= 1
                if kept[p] == 0 and not gone[p]:
                    gone[p] = True
                    queue[size] = p
                    size += 1
