"""Searches over a grid's cells for replanning (numba, cached on disk).

The model is stored per cell of an H x W grid (state ``g = r * W + c``, walls included), each row
``g * A + a`` with exactly ``width`` outcome slots (unused slots have probability 0). A move only
ever lands in the 3 x 3 neighbourhood of its cell, so the rows that may lead to a cell are those of
its neighbours: no reverse adjacency is kept, and editing a cell's rows needs no index rebuilt.
"""

from __future__ import annotations

import numpy as np

from mazeplan.jitcache import njit


@njit(cache=True, inline="always")
def _row_hits(succ, prob, row, width, t):  # type: ignore[no-untyped-def]
    """Whether row ``row`` has an outcome of positive probability in cell ``t``."""
    j, end = row * width, (row + 1) * width
    while j < end:
        if succ[j] == t and prob[j] > 0.0:
            return True
        j += 1
    return False


@njit(cache=True, nogil=True)
def upstream(succ, prob, width, n_actions, n_cols, policy, inside, loose, seeds, mark):  # type: ignore[no-untyped-def]
    """The cells whose values may change when those of ``seeds`` do: ``seeds``, the ``inside`` cells
    whose policy row leads (transitively) into them, and the ``loose`` cells (states without a proper
    policy) with any row that does. ``mark`` is [S] bool scratch, all False (left so). Returns the
    cells in ascending order.  # [n] int64"""
    n_rows = inside.shape[0] // n_cols
    queue = np.empty(inside.shape[0], dtype=np.int64)
    n = 0
    for i in range(seeds.shape[0]):
        s = seeds[i]
        if not mark[s]:
            mark[s] = True
            queue[n] = s
            n += 1
    head = 0
    while head < n:
        t = queue[head]
        head += 1
        r, c = t // n_cols, t % n_cols
        for dr in range(-1, 2):
            for dc in range(-1, 2):
                rr, cc = r + dr, c + dc
                if rr < 0 or rr >= n_rows or cc < 0 or cc >= n_cols:
                    continue
                s = rr * n_cols + cc
                if mark[s]:
                    continue
                hit = inside[s] and _row_hits(succ, prob, s * n_actions + policy[s], width, t)
                if not hit and loose[s]:
                    for a in range(n_actions):
                        if _row_hits(succ, prob, s * n_actions + a, width, t):
                            hit = True
                            break
                if hit:
                    mark[s] = True
                    queue[n] = s
                    n += 1
    return _collect(mark, queue, n)


@njit(cache=True, nogil=True)
def touching(succ, prob, width, n_actions, n_cols, inside, states, mark):  # type: ignore[no-untyped-def]
    """The ``inside`` cells not in ``states`` with a row (any action) that may land in ``states``:
    those whose Q-values change when the values of ``states`` do. ``mark`` as for :func:`upstream`.
    Returns them in ascending order.  # [n] int64"""
    n_rows = inside.shape[0] // n_cols
    for i in range(states.shape[0]):
        mark[states[i]] = True
    found = np.empty(inside.shape[0], dtype=np.int64)
    n = 0
    for i in range(states.shape[0]):
        t = states[i]
        r, c = t // n_cols, t % n_cols
        for dr in range(-1, 2):
            for dc in range(-1, 2):
                rr, cc = r + dr, c + dc
                if rr < 0 or rr >= n_rows or cc < 0 or cc >= n_cols:
                    continue
                s = rr * n_cols + cc
                if mark[s] or not inside[s]:
                    continue
                for a in range(n_actions):
                    if _row_hits(succ, prob, s * n_actions + a, width, t):
                        mark[s] = True
                        found[n] = s
                        n += 1
                        break
    out = _collect(mark, found, n)
    for i in range(states.shape[0]):
        mark[states[i]] = False
    return out


@njit(cache=True, nogil=True)
def _collect(mark, found, n):  # type: ignore[no-untyped-def]
    """``found[:n]`` sorted, unmarked (a sort of the few found: the grid may be far larger)."""
    out = np.sort(found[:n])
    for i in range(n):
        mark[out[i]] = False
    return out
