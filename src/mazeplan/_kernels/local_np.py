"""Numpy twins of :mod:`mazeplan._kernels.local` (same arguments, same results; no numba).

The grid store as there: each row ``g * A + a`` of an H x W grid has ``width`` outcome slots, and a
move lands only in its cell's 3 x 3 neighbourhood. :func:`upstream` and :func:`touching` look at the
neighbourhoods of a whole frontier per numpy call (O(the cells found), not O(the grid));
:func:`certify` is the compiled kernel's queue over Python lists, in its order; :func:`upstream_kept` is plain
Python over the arrays, and :mod:`mazeplan._kernels.local` compiles this same function.
"""

from __future__ import annotations

import numpy as np


def _around(cells: np.ndarray, n_cells: int, n_cols: int) -> np.ndarray:
    """The cells of the 3 x 3 neighbourhoods of ``cells`` (within the grid), ascending, each once."""
    n_rows = n_cells // n_cols
    r, c = cells // n_cols, cells % n_cols
    d = np.arange(-1, 2)
    rr = (r[:, None, None] + d[None, :, None]) + 0 * d[None, None, :]
    cc = (c[:, None, None] + 0 * d[None, :, None]) + d[None, None, :]
    ok = (rr >= 0) & (rr < n_rows) & (cc >= 0) & (cc < n_cols)
    return np.unique(rr[ok] * n_cols + cc[ok]).astype(np.int64)


def _hits(succ, prob, width, rows, target):  # type: ignore[no-untyped-def]
    """Per row of ``rows``: whether it has an outcome of positive probability in a ``target`` cell.  # [n] bool"""
    slots = rows[:, None] * width + np.arange(width)
    return ((prob[slots] > 0.0) & target[succ[slots]]).any(axis=1)


def upstream(succ, prob, width, n_actions, n_cols, policy, inside, loose, seeds, mark):  # type: ignore[no-untyped-def]
    """Twin of :func:`mazeplan._kernels.local.upstream` (a frontier at a time; ``mark`` unused, left
    False)."""
    n = inside.shape[0]
    found = np.zeros(n, dtype=bool)
    front = np.unique(np.asarray(seeds, dtype=np.int64))
    found[front] = True
    while front.size:
        cand = _around(front, n, n_cols)
        cand = cand[~found[cand] & (inside[cand] | loose[cand])]
        if not cand.size:
            break
        hit = np.zeros(cand.size, dtype=bool)
        own = cand[inside[cand]]
        hit[inside[cand]] = _hits(succ, prob, width, own * n_actions + policy[own], found)
        free = loose[cand] & ~hit
        if free.any():
            rows = (cand[free][:, None] * n_actions + np.arange(n_actions)).ravel()
            hit[free] = _hits(succ, prob, width, rows, found).reshape(-1, n_actions).any(axis=1)
        front = cand[hit]
        found[front] = True
    return np.flatnonzero(found).astype(np.int64)


def touching(succ, prob, width, n_actions, n_cols, inside, states, mark):  # type: ignore[no-untyped-def]
    """Twin of :func:`mazeplan._kernels.local.touching` (``mark`` unused, left False)."""
    n = inside.shape[0]
    member = np.zeros(n, dtype=bool)
    member[states] = True
    cand = _around(np.asarray(states, dtype=np.int64), n, n_cols)
    cand = cand[inside[cand] & ~member[cand]]
    rows = (cand[:, None] * n_actions + np.arange(n_actions)).ravel()
    return cand[_hits(succ, prob, width, rows, member).reshape(-1, n_actions).any(axis=1)]


def certify(succ, prob, reward, gamma, width, n_actions, n_cols, values, policy, region, in_region, loose,  # type: ignore[no-untyped-def]
            tie_tol, tie_cap):
    """Twin of :func:`mazeplan._kernels.local.certify`: the same queue, in the same order (so the same
    states, actions and order found)."""
    n_rows = in_region.shape[0] // n_cols
    queue = region.tolist()
    cap = 9 * len(queue) + 1
    found: list[int] = []
    head = 0
    g = float(gamma)
    while head < len(queue):
        s = queue[head]
        head += 1
        if not in_region[s] or loose[s]:
            continue
        v_old = float(values[s, 0])
        margin = min(tie_tol * max(1.0, abs(v_old)), tie_cap)
        cur = int(policy[s, 0])
        for i in range(n_actions):
            a = cur if i == 0 else (i - 1 if i - 1 < cur else i)
            lo = (s * n_actions + a) * width
            q, p_self, ok = float(reward[s, a]), 0.0, True
            for t, p in zip(succ[lo:lo + width].tolist(), prob[lo:lo + width].tolist()):
                if p == 0.0:
                    continue
                if t == s:
                    p_self += p
                elif in_region[t]:
                    ok = False
                    break
                else:
                    q += g * p * float(values[t, 0])
            if not ok or 1.0 - g * p_self <= 1e-12:
                continue
            if abs(q / (1.0 - g * p_self) - v_old) <= margin:
                in_region[s] = False
                policy[s, 0] = a
                found.append(s)
                r, c = s // n_cols, s % n_cols
                for dr in (-1, 0, 1):
                    for dc in (-1, 0, 1):
                        rr, cc = r + dr, c + dc
                        if 0 <= rr < n_rows and 0 <= cc < n_cols and in_region[rr * n_cols + cc] and len(queue) < cap:
                            queue.append(rr * n_cols + cc)
                break
    return np.array(found, dtype=np.int64)


def clear_rows(cells, n_actions, width, out_succ, out_prob):  # type: ignore[no-untyped-def]
    """Twin of :func:`mazeplan._kernels.local.clear_rows`."""
    slots = (cells[:, None] * (n_actions * width) + np.arange(n_actions * width)).ravel()
    out_succ[slots] = np.repeat(cells, n_actions * width)
    out_prob[slots] = 0.0


def write_rows(indptr, succ, prob, cells_of, states, n_actions, width, out_succ, out_prob):  # type: ignore[no-untyped-def]
    """Twin of :func:`mazeplan._kernels.local.write_rows` (whole arrays at a time)."""
    cells = cells_of[states]
    clear_rows(cells, n_actions, width, out_succ, out_prob)
    rows = (states[:, None] * n_actions + np.arange(n_actions)).ravel()
    starts = indptr[rows].astype(np.int64)
    counts = (indptr[rows + 1] - indptr[rows]).astype(np.int64)
    first = np.cumsum(counts) - counts
    step = np.arange(int(counts.sum())) - np.repeat(first, counts)
    src = np.repeat(starts, counts) + step
    dest = np.repeat((cells[:, None] * n_actions + np.arange(n_actions)).ravel() * width, counts) + step
    out_succ[dest] = cells_of[succ[src]]
    out_prob[dest] = prob[src]


def upstream_kept(succ, reward, gamma, n_actions, n_cols, values, policy, inside, loose, terminal, seeds,  # type: ignore[no-untyped-def]
                  choice, tie_tol, tie_cap):
    """The states upstream of ``seeds`` whose values may change, on a deterministic grid store (one outcome slot a
    row), found as LPA* does: a state found upstream (a seed first, or one whose policy row leads into a state
    found) is expanded only if it cannot keep its value. It keeps it (not ``loose``) with an action, the stored
    one tried first, whose value (the other values fixed; a self-loop solved) is within the tie margin of the
    stored one (as :func:`certify`) and whose successor's value holds: following the policy from there reaches
    the goal, a state whose value holds, or a cycle, and neither a state found nor a ``loose`` one. That action
    goes to ``choice`` ([S] int scratch, -1 elsewhere; the policy is left as it is) and its upstream is not
    searched. ``loose`` states (without a proper policy) with any row into a state found are found too, never
    kept. Returns the states found and not kept, ascending, and those kept, in the order found.  # [n], [m] int64

    Plain Python here, and the compiled kernel :func:`mazeplan._kernels.local.upstream_kept` is this same function
    compiled: one source for both."""
    n = inside.shape[0]
    n_rows = n // n_cols
    found = np.zeros(n, dtype=np.bool_)
    holds = np.zeros(n, dtype=np.bool_)  # values known to hold (a walk ended well, or kept)
    doomed = np.zeros(n, dtype=np.bool_)  # walks from here met a state found: not known to hold
    walking = np.zeros(n, dtype=np.bool_)
    walk = np.empty(n, dtype=np.int64)
    queue = np.empty(n, dtype=np.int64)
    kept = np.empty(n, dtype=np.int64)
    nq = 0
    nk = 0
    for i in range(seeds.shape[0]):
        s = seeds[i]
        if not found[s]:
            found[s] = True
            queue[nq] = s
            nq += 1
    head = 0
    while head < nq:
        c = queue[head]
        head += 1
        if not loose[c]:
            v_old = values[c, 0]
            margin = min(tie_tol * max(1.0, abs(v_old)), tie_cap)
            cur = policy[c, 0]
            for i in range(n_actions):
                a = cur if i == 0 else (i - 1 if i - 1 < cur else i)
                u = succ[c * n_actions + a]
                if u == c:
                    if 1.0 - gamma <= 1e-12 or abs(reward[c, a] / (1.0 - gamma) - v_old) > margin:
                        continue
                elif found[u] or abs(reward[c, a] + gamma * values[u, 0] - v_old) > margin:
                    continue
                else:
                    x = u
                    nw = 0
                    ok = False
                    while True:
                        if terminal[x] or holds[x]:
                            ok = True
                            break
                        if found[x] or loose[x] or doomed[x]:
                            break
                        if walking[x]:  # a cycle that meets no state found
                            ok = True
                            break
                        walking[x] = True
                        walk[nw] = x
                        nw += 1
                        b = choice[x] if choice[x] >= 0 else policy[x, 0]
                        x = succ[x * n_actions + b]
                    for j in range(nw):
                        walking[walk[j]] = False
                        if ok:
                            holds[walk[j]] = True
                        else:
                            doomed[walk[j]] = True
                    if not ok:
                        continue
                found[c] = False
                holds[c] = True
                choice[c] = a
                kept[nk] = c
                nk += 1
                break
        if not found[c]:
            continue
        r, cc0 = c // n_cols, c % n_cols
        for dr in range(-1, 2):
            for dc in range(-1, 2):
                rr, cc = r + dr, cc0 + dc
                if rr < 0 or rr >= n_rows or cc < 0 or cc >= n_cols:
                    continue
                s = rr * n_cols + cc
                if found[s] or holds[s]:
                    continue
                hit = inside[s] and succ[s * n_actions + policy[s, 0]] == c
                if not hit and loose[s]:
                    for a in range(n_actions):
                        if succ[s * n_actions + a] == c:
                            hit = True
                            break
                if hit:
                    found[s] = True
                    queue[nq] = s
                    nq += 1
    rest = np.empty(nq, dtype=np.int64)
    m = 0
    for i in range(nq):
        if found[queue[i]]:
            rest[m] = queue[i]
            m += 1
    return np.sort(rest[:m]), kept[:nk].copy()
