"""Numpy twins of :mod:`mazeplan._kernels.upstream` (same arguments, same results; no numba).

Each search runs level by level, a whole frontier per numpy call, so a small maze is solved without
compiling anything (:func:`mazeplan._kernels.pick`).
"""

from __future__ import annotations

import numpy as np


def gather(ptr: np.ndarray, data: np.ndarray, states: np.ndarray) -> np.ndarray:
    """``data[ptr[s]:ptr[s + 1]]`` for every s of ``states``, concatenated.  # [sum of lengths]"""
    lo = ptr[states].astype(np.int64)
    n = ptr[states + 1].astype(np.int64) - lo
    if n.size == 0 or not n.any():
        return data[:0]
    start = np.repeat(lo - np.concatenate(([0], np.cumsum(n)[:-1])), n)
    return data[start + np.arange(int(n.sum()))]


def incoming(indptr, succ, rows, ptr):  # type: ignore[no-untyped-def]
    """Twin of :func:`mazeplan._kernels.upstream.incoming` (a stable sort of the outcomes by successor)."""
    n_states = ptr.shape[0] - 1
    ptr[1:] += np.cumsum(np.bincount(succ, minlength=n_states))
    row_of = np.repeat(np.arange(indptr.shape[0] - 1), np.diff(indptr))
    rows[:] = row_of[np.argsort(succ, kind="stable")]


def upstream(in_ptr, in_rows, policy, k, inside, changed, n_actions, mark):  # type: ignore[no-untyped-def]
    """Twin of :func:`mazeplan._kernels.upstream.upstream` (breadth first, a frontier at a time)."""
    found = np.zeros(inside.shape[0], dtype=bool)
    front = np.unique(changed[inside[changed]])
    found[front] = True
    while front.size:
        r = gather(in_ptr, in_rows, front).astype(np.int64)
        s = r // n_actions
        s = s[(policy[s, k] == r - s * n_actions) & inside[s] & ~found[s]]
        front = np.unique(s)
        found[front] = True
    return np.flatnonzero(found).astype(np.int64)


def touching(in_ptr, in_rows, inside, states, n_actions, mark):  # type: ignore[no-untyped-def]
    """Twin of :func:`mazeplan._kernels.upstream.touching`."""
    near = np.concatenate((np.asarray(states, dtype=np.int64),
                           gather(in_ptr, in_rows, states).astype(np.int64) // n_actions))
    return np.unique(near[inside[near]])


def moves_to(in_ptr, in_rows, targets, n_actions):  # type: ignore[no-untyped-def]
    """Twin of :func:`mazeplan._kernels.upstream.moves_to` (breadth first, a level at a time)."""
    dist = np.full(in_ptr.shape[0] - 1, -1, dtype=np.int64)
    front = np.unique(targets)
    level = 0
    while front.size:
        dist[front] = level
        s = gather(in_ptr, in_rows, front).astype(np.int64) // n_actions
        front = np.unique(s[dist[s] < 0])
        level += 1
    return dist


def prune(in_ptr, in_rows, alive, n_actions, n_states):  # type: ignore[no-untyped-def]
    """Twin of :func:`mazeplan._kernels.upstream.prune` (the same greatest fixed point, a wave at a time)."""
    kept = np.bincount(np.flatnonzero(alive) // n_actions, minlength=n_states)
    gone = kept == 0
    front = np.flatnonzero(gone)
    while front.size:
        r = np.unique(gather(in_ptr, in_rows, front))
        r = r[alive[r]]
        alive[r] = False
        kept -= np.bincount(r // n_actions, minlength=n_states)
        front = np.flatnonzero((kept == 0) & ~gone)
        gone[front] = True


def propagate(indptr, succ, prob, reward, gamma, values, policy, k, in_ptr, in_rows, inside, seeds,  # type: ignore[no-untyped-def]
              tie_tol, tie_cap, rise, budget, queued, mark):
    """Twin of :func:`mazeplan._kernels.upstream.propagate`: the same first-in first-out worklist, in
    its order and arithmetic, over Python lists (``queued`` and ``mark`` unused, left False)."""
    n_actions = reward.shape[1]
    g = float(gamma[k])
    ptr, out, pr = indptr.tolist(), succ.tolist(), prob.tolist()
    iptr, irows = in_ptr.tolist(), in_rows.tolist()
    ins = inside.tolist()
    v = values[:, k].tolist()
    act = policy[:, k].tolist()
    r = reward[:, :, k].tolist()
    found = {int(s) for s in seeds.tolist() if ins[s]}
    waiting: set[int] = set()
    queue: list[int] = []
    for s in seeds.tolist():
        if s not in waiting:
            waiting.add(s)
            queue.append(s)
    head = pops = 0
    while head < len(queue) and pops < budget:
        s = queue[head]
        head += 1
        waiting.discard(s)
        pops += 1
        q = []
        for a in range(n_actions):
            row = s * n_actions + a
            acc = 0.0
            for e in range(ptr[row], ptr[row + 1]):
                acc += pr[e] * v[out[e]]
            q.append(r[s][a] + g * acc)
        best = max(q)
        cur = act[s]
        tol = min(tie_tol * max(1.0, abs(best)), tie_cap)
        if cur < 0 or q[cur] < best - tol:
            cur = next(a for a in range(n_actions) if q[a] >= best - tol)
            if cur != act[s]:
                act[s] = cur
                if ins[s]:
                    found.add(s)
        row = s * n_actions + cur
        acc = own = 0.0
        for e in range(ptr[row], ptr[row + 1]):
            if out[e] == s:
                own += pr[e]
            else:
                acc += pr[e] * v[out[e]]
        denom = 1.0 - g * own
        if denom <= 1e-12:
            continue
        x = (r[s][cur] + g * acc) / denom
        if x > v[s] + rise:
            v[s] = x
            for j in range(iptr[s], iptr[s + 1]):
                p = irows[j] // n_actions
                if ins[p] and p not in waiting:
                    waiting.add(p)
                    queue.append(p)
    values[:, k] = v
    policy[:, k] = act
    return np.array(sorted(found), dtype=np.int64)
