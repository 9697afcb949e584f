"""Searches over a grid's cells for replanning (numba, cached on disk).

The model is stored per cell of an H x W grid (state ``g = r * W + c``, walls included), each row
``g * A + a`` with exactly ``width`` outcome slots (unused slots have probability 0). A move only
ever lands in the 3 x 3 neighbourhood of its cell, so the rows that may lead to a cell are those of
its neighbours: no reverse adjacency is kept, and editing a cell's rows needs no index rebuilt.
The numpy twins are in :mod:`mazeplan._kernels.local_np`; :func:`upstream_kept` (walks along a policy, one
state at a time: no frontier to vectorise) is that module's plain function compiled, one source for both.
"""

from __future__ import annotations

import numpy as np

from mazeplan._kernels import local_np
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


@njit(cache=True, nogil=True)
def certify(succ, prob, reward, gamma, width, n_actions, n_cols, values, policy, region, in_region, loose,  # type: ignore[no-untyped-def]
            tie_tol, tie_cap):
    """The states of ``region`` whose stored value provably holds: those, not ``loose``, with an action whose
    outcomes all land outside the region, on a state certified before, or on the state itself, and whose value
    under it (the self-loop solved, the other values fixed) is within the tie margin (``tie_tol`` relative to
    ``max(1, |V|)``, at most ``tie_cap``) of the stored one. The first such action (the stored one tried
    first) becomes the state's policy, the value is kept, and ``in_region`` (the region's cells, [S] bool)
    is cleared there; the states left in it must be re-solved. On a grid with equal-length detours this
    is most of the region (as LPA* touches only the states whose distance changes). ``reward``: [S, A].
    ``loose`` ([S] bool): the states without a proper policy (and those just opened, not known yet); they are
    never certified, as a kept value would keep a stale flag (a change may have opened a route from them to
    the goal, which only re-solving finds), but they stay in the region, so no action into them certifies.
    Returns the certified states in the order found.  # [n] int64"""
    n_rows = in_region.shape[0] // n_cols
    cap = 9 * region.shape[0] + 1
    queue = np.empty(cap, dtype=np.int64)
    queue[:region.shape[0]] = region
    n, head = region.shape[0], 0
    found = np.empty(region.shape[0], dtype=np.int64)
    k = 0
    while head < n:
        s = queue[head]
        head += 1
        if not in_region[s] or loose[s]:
            continue
        v_old = values[s, 0]
        margin = min(tie_tol * max(1.0, abs(v_old)), tie_cap)
        for i in range(n_actions):
            a = policy[s, 0] if i == 0 else (i - 1 if i - 1 < policy[s, 0] else i)
            q, p_self, ok = reward[s, a], 0.0, True
            for j in range((s * n_actions + a) * width, (s * n_actions + a + 1) * width):
                p = prob[j]
                if p == 0.0:
                    continue
                t = succ[j]
                if t == s:
                    p_self += p
                elif in_region[t]:
                    ok = False
                    break
                else:
                    q += gamma * p * values[t, 0]
            if not ok or 1.0 - gamma * p_self <= 1e-12:
                continue
            if abs(q / (1.0 - gamma * p_self) - v_old) <= margin:
                in_region[s] = False
                policy[s, 0] = a
                found[k] = s
                k += 1
                r, c = s // n_cols, s % n_cols
                for dr in range(-1, 2):
                    for dc in range(-1, 2):
                        rr, cc = r + dr, c + dc
                        if 0 <= rr < n_rows and 0 <= cc < n_cols and in_region[rr * n_cols + cc] and n < cap:
                            queue[n] = rr * n_cols + cc
                            n += 1
                break
    return found[:k]


@njit(cache=True, nogil=True)
def write_rows(indptr, succ, prob, cells_of, states, n_actions, width, out_succ, out_prob):  # type: ignore[no-untyped-def]
    """Copy the rows of ``states`` of a compact model (``indptr``, ``succ``, ``prob``; state ``s``'s cell in the
    store is ``cells_of[s]``) to the store's rows (``width`` slots each, the unused ones staying put at the cell
    with probability 0). O(the slots written)."""
    for i in range(states.shape[0]):
        s = states[i]
        g = cells_of[s]
        for a in range(n_actions):
            lo, hi = indptr[s * n_actions + a], indptr[s * n_actions + a + 1]
            base = (g * n_actions + a) * width
            for k in range(width):
                if k < hi - lo:
                    out_succ[base + k] = cells_of[succ[lo + k]]
                    out_prob[base + k] = prob[lo + k]
                else:
                    out_succ[base + k] = g
                    out_prob[base + k] = 0.0


@njit(cache=True, nogil=True)
def clear_rows(cells, n_actions, width, out_succ, out_prob):  # type: ignore[no-untyped-def]
    """Set every slot of the rows of ``cells`` to stay put with probability 0 (a wall's rows)."""
    for i in range(cells.shape[0]):
        g = cells[i]
        for j in range(g * n_actions * width, (g + 1) * n_actions * width):
            out_succ[j] = g
            out_prob[j] = 0.0


#: :func:`mazeplan._kernels.local_np.upstream_kept` compiled (its one source, a plain loop).
upstream_kept = njit(cache=True, nogil=True)(local_np.upstream_kept)
