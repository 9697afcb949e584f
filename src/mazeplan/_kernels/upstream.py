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
    return _collect(mark, queue, n)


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
    return _collect(mark, found, n)


@njit(cache=True, inline="always")
def _add(s, inside, mark, found, n):  # type: ignore[no-untyped-def]
    """Append ``s`` to ``found[:n]`` if it is inside and unmarked; returns the new count."""
    if inside[s] and not mark[s]:
        mark[s] = True
        found[n] = s
        return n + 1
    return n


@njit(cache=True, nogil=True)
def _collect(mark, found, n):  # type: ignore[no-untyped-def]
    """The ``n`` marked states ``found[:n]`` in ascending order, unmarked: sorted when they are few,
    else by a scan of ``mark`` (cheaper than sorting many; a scan of every state each time is what
    made policy iteration's late steps, a few thousand states of millions, cost O(S) each)."""
    if n * 64 < mark.shape[0]:
        out = np.sort(found[:n])
        for i in range(n):
            mark[out[i]] = False
        return out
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


@njit(cache=True, nogil=True)
def propagate(indptr, succ, prob, reward, gamma, values, policy, k, in_ptr, in_rows, inside, seeds,  # type: ignore[no-untyped-def]
              tie_tol, tie_cap, rise, budget, queued, mark):
    """Greedy Gauss-Seidel backups of column ``k``, spreading upstream from ``seeds`` (states whose
    action was just improved) through a first-in first-out worklist: a state whose value rises by
    more than ``rise`` queues the ``inside`` states with an outcome at it, and each popped state
    takes the greedy action (the tie rule of :func:`mazeplan._kernels.bellman.improve`) and
    its backup with the self-loop divided out when that is higher. From a policy's exact values
    (a lower bound of the optimal ones) values only rise and stay lower bounds; a better route
    crosses the maze in one call instead of one policy-iteration step per few states. Stops after
    ``budget`` backups. Returns the states whose action changed, ``seeds`` included, ascending;
    every state whose value rose is upstream of them in the new policy graph. ``queued`` and
    ``mark`` are [S] bool scratch, all False (left so)."""
    n_actions = reward.shape[1]
    n_states = inside.shape[0]
    g = gamma[k]
    queue = np.empty(n_states, dtype=np.int64)  # a ring: each state is in it at most once
    found = np.empty(n_states, dtype=np.int64)
    q = np.empty(n_actions)
    head = 0
    count = 0
    n_found = 0
    for i in range(seeds.shape[0]):
        s = seeds[i]
        n_found = _add(s, inside, mark, found, n_found)
        if not queued[s]:
            queued[s] = True
            queue[(head + count) % n_states] = s
            count += 1
    pops = 0
    while count > 0 and pops < budget:
        s = queue[head]
        head = (head + 1) % n_states
        count -= 1
        queued[s] = False
        pops += 1
        best = -np.inf
        for a in range(n_actions):
            row = s * n_actions + a
            acc = 0.0
            for e in range(indptr[row], indptr[row + 1]):
                acc += prob[e] * values[succ[e], k]
            q[a] = reward[s, a, k] + g * acc
            if q[a] > best:
                best = q[a]
        cur = policy[s, k]
        tol = min(tie_tol * max(1.0, abs(best)), tie_cap)
        if cur < 0 or q[cur] < best - tol:
            for a in range(n_actions):
                if q[a] >= best - tol:
                    cur = a
                    break
            if cur != policy[s, k]:
                policy[s, k] = cur
                n_found = _add(s, inside, mark, found, n_found)
        row = s * n_actions + cur
        acc = 0.0
        own = 0.0
        for e in range(indptr[row], indptr[row + 1]):
            if succ[e] == s:
                own += prob[e]
            else:
                acc += prob[e] * values[succ[e], k]
        denom = 1.0 - g * own
        if denom <= 1e-12:
            continue
        v = (reward[s, cur, k] + g * acc) / denom
        if v > values[s, k] + rise:
            values[s, k] = v
            for j in range(in_ptr[s], in_ptr[s + 1]):
                p = in_rows[j] // n_actions
                if inside[p] and not queued[p]:
                    queued[p] = True
                    queue[(head + count) % n_states] = p
                    count += 1
    while count > 0:  # the budget ran out: unqueue the rest
        queued[queue[head]] = False
        head = (head + 1) % n_states
        count -= 1
    return _collect(mark, found, n_found)
