"""Compiled Bellman kernels over the compact MDP (numba, cached on disk).

Every kernel has a plain-numpy twin in :mod:`mazeplan._kernels.bellman_np`, which the tests
compare against. All kernels work on K value columns at once (K reward policies or discounts
sharing one set of transitions; K = 1 for a single solve), with the column axis innermost so
that each successor lookup serves every column:

- ``reward``: [S, A, K] expected rewards; ``gamma``: [K]; ``values``: [S, K]; ``policy``: [S, K].
- ``order``: the states to update, grouped into blocks ``order[block_ptr[b]:block_ptr[b + 1]]``
  that are solved one after the other (a block only depends on itself and on earlier blocks).
- ``live``: [K] bool, the columns still running; other columns are left untouched, so a
  column's arithmetic is the same whatever the other columns do.
"""

from __future__ import annotations

import numpy as np

from mazeplan.jitcache import njit

#: Below this, 1 - gamma * p(self) counts as zero: the action surely stays put forever.
_SURE_LOOP = 1e-12


@njit(cache=True, nogil=True)
def sweep_blocks(indptr, succ, prob, reward, gamma, values, policy, greedy, order, block_ptr, tol,  # type: ignore[no-untyped-def]
                 max_sweeps, solved, live, residuals, backups, sweeps):
    """Gauss-Seidel sweeps, block by block, alternating forward and backward within a block.

    ``greedy``: backups take the best action (value iteration), else ``policy``'s action
    (policy evaluation). ``solved``: the self-loop of each backup is solved exactly,
    ``V(s) = (r + gamma * sum_{s' != s} p V(s')) / (1 - gamma * p(s | s, a))``, the fixed point of
    repeating that one backup (same fixed point as the plain backup); else the plain in-place
    backup of the paper's Algorithm 1.

    A block stops for column k when its largest change in a sweep is below ``tol`` or after
    ``max_sweeps`` sweeps; a block of one state is exact after one solved backup.
    Writes ``residuals[i, k]`` (max over blocks of the largest change in sweep i; sweeps past the
    end fold into the last row), adds the state backups to ``backups[k]``, sets ``sweeps[k]``
    to the most sweeps any block took. Returns [K] bool: every block met ``tol``.
    """
    n_actions = reward.shape[1]
    n_cols = values.shape[1]
    cap = residuals.shape[0]
    ok = np.ones(n_cols, dtype=np.bool_)
    if n_cols == 1:  # the same arithmetic without the column loops (a single solve)
        if live[0]:
            ok[0] = _sweep_one(indptr, succ, prob, reward, gamma[0], values, policy, greedy, order, block_ptr, tol,
                               max_sweeps, solved, residuals, backups, sweeps)
        return ok
    run = np.zeros(n_cols, dtype=np.bool_)
    acc = np.zeros(n_cols)
    best = np.zeros(n_cols)
    delta = np.zeros(n_cols)
    for b in range(block_ptr.shape[0] - 1):
        lo, hi = block_ptr[b], block_ptr[b + 1]
        if hi == lo:
            continue
        single = solved and hi - lo == 1
        n_run = 0
        for k in range(n_cols):
            run[k] = live[k]
            if run[k]:
                n_run += 1
        i = 0
        while n_run > 0 and i < max_sweeps:
            backward = i % 2 == 1
            for k in range(n_cols):
                delta[k] = 0.0
            for j in range(hi - lo):
                s = order[hi - 1 - j] if backward else order[lo + j]
                if greedy:
                    for k in range(n_cols):
                        best[k] = -np.inf
                    for a in range(n_actions):
                        row = s * n_actions + a
                        own = 0.0
                        for k in range(n_cols):
                            acc[k] = 0.0
                        for e in range(indptr[row], indptr[row + 1]):
                            t = succ[e]
                            p = prob[e]
                            if solved and t == s:
                                own += p
                            else:
                                for k in range(n_cols):  # every column, so that the loop vectorizes
                                    acc[k] += p * values[t, k]
                        for k in range(n_cols):
                            if run[k]:
                                q = _finish(reward[s, a, k], gamma[k], acc[k], own, solved)
                                if q > best[k]:
                                    best[k] = q
                else:
                    for k in range(n_cols):
                        if run[k]:
                            best[k] = _backup(indptr, succ, prob, reward, values, gamma[k], s,
                                              policy[s, k], n_actions, k, solved, False)
                for k in range(n_cols):
                    if run[k]:
                        d = abs(best[k] - values[s, k])
                        if d > delta[k]:
                            delta[k] = d
                        values[s, k] = best[k]
            slot = i if i < cap else cap - 1
            for k in range(n_cols):
                if run[k]:
                    backups[k] += hi - lo
                    if delta[k] > residuals[slot, k]:
                        residuals[slot, k] = delta[k]
            i += 1
            for k in range(n_cols):
                if run[k] and (delta[k] < tol or single):
                    run[k] = False
                    n_run -= 1
                    if i > sweeps[k]:
                        sweeps[k] = i
        for k in range(n_cols):
            if run[k]:
                ok[k] = False
                if i > sweeps[k]:
                    sweeps[k] = i
    return ok


@njit(cache=True, nogil=True)
def _sweep_one(indptr, succ, prob, reward, g, values, policy, greedy, order, block_ptr, tol, max_sweeps,  # type: ignore[no-untyped-def]
               solved, residuals, backups, sweeps):
    """:func:`sweep_blocks` for one column."""
    n_actions = reward.shape[1]
    cap = residuals.shape[0]
    ok = True
    for b in range(block_ptr.shape[0] - 1):
        lo, hi = block_ptr[b], block_ptr[b + 1]
        if hi == lo:
            continue
        single = solved and hi - lo == 1
        i = 0
        done = False
        while i < max_sweeps:
            backward = i % 2 == 1
            delta = 0.0
            for j in range(hi - lo):
                s = order[hi - 1 - j] if backward else order[lo + j]
                if greedy:
                    best = -np.inf
                    for a in range(n_actions):
                        q = _backup(indptr, succ, prob, reward, values, g, s, a, n_actions, 0, solved, True)
                        if q > best:
                            best = q
                else:
                    best = _backup(indptr, succ, prob, reward, values, g, s, policy[s, 0], n_actions, 0, solved, False)
                d = abs(best - values[s, 0])
                if d > delta:
                    delta = d
                values[s, 0] = best
            backups[0] += hi - lo
            slot = i if i < cap else cap - 1
            if delta > residuals[slot, 0]:
                residuals[slot, 0] = delta
            i += 1
            if delta < tol or single:
                done = True
                break
        if i > sweeps[0]:
            sweeps[0] = i
        if not done:
            ok = False
    return ok


@njit(cache=True, inline="always")
def _finish(r, g, acc, own, solved):  # type: ignore[no-untyped-def]
    if not solved:
        return r + g * acc
    denom = 1.0 - g * own
    if denom <= _SURE_LOOP:  # stays put forever: worth 0 if it earns nothing (a place to rest), else -inf
        return 0.0 if r == 0.0 else -np.inf
    return (r + g * acc) / denom


@njit(cache=True, inline="always")
def _backup(indptr, succ, prob, reward, values, g, s, a, n_actions, k, solved, greedy):  # type: ignore[no-untyped-def]
    """One backup of action ``a`` (self-loop solved if ``solved``). An action that surely stays put
    has no finite fixed point unless it earns 0 (then staying is worth 0): -inf in a greedy backup
    (never the best), the plain backup in a policy's (a sweep of modified PI from start values may
    meet such a policy; -inf would spread and never recover)."""
    row = s * n_actions + a
    acc = 0.0
    own = 0.0
    for e in range(indptr[row], indptr[row + 1]):
        t = succ[e]
        if solved and t == s:
            own += prob[e]
        else:
            acc += prob[e] * values[t, k]
    if solved and not greedy and 1.0 - g * own <= _SURE_LOOP:
        return reward[s, a, k] + g * (acc + own * values[s, k])
    return _finish(reward[s, a, k], g, acc, own, solved)


@njit(cache=True, nogil=True)
def improve(indptr, succ, prob, reward, gamma, values, policy, order, tie_tol, tie_cap, live, changed,  # type: ignore[no-untyped-def]
            residual):
    """Greedy improvement in place; keeps an action unless another beats it by more than the tie margin.

    The margin is tie_tol relative to max(1, |best|), at most tie_cap; a replaced action becomes
    the lowest-index action within that margin of the best. Sets ``changed[k]`` (states whose
    action changed) and ``residual[k]`` (Bellman residual max_s |max_a Q(s, a) - V(s)|) for live
    columns. Each state's result depends on no other's: ``order`` can be split.
    """
    n_actions = reward.shape[1]
    n_cols = values.shape[1]
    q = np.empty((n_actions, n_cols))
    for k in range(n_cols):
        if live[k]:
            changed[k] = 0
            residual[k] = 0.0
    for i in range(order.shape[0]):
        s = order[i]
        for a in range(n_actions):
            row = s * n_actions + a
            for k in range(n_cols):
                q[a, k] = 0.0
            for e in range(indptr[row], indptr[row + 1]):
                t = succ[e]
                p = prob[e]
                for k in range(n_cols):
                    if live[k]:
                        q[a, k] += p * values[t, k]
            for k in range(n_cols):
                q[a, k] = reward[s, a, k] + gamma[k] * q[a, k]
        for k in range(n_cols):
            if not live[k]:
                continue
            best = -np.inf
            for a in range(n_actions):
                if q[a, k] > best:
                    best = q[a, k]
            r = abs(best - values[s, k])
            if r > residual[k]:
                residual[k] = r
            cur = policy[s, k]
            tol = min(tie_tol * max(1.0, abs(best)), tie_cap)
            if cur < 0 or q[cur, k] < best - tol:
                for a in range(n_actions):
                    if q[a, k] >= best - tol:
                        if a != cur:
                            changed[k] += 1
                        policy[s, k] = a
                        break


@njit(cache=True, nogil=True)
def evaluate_chain(indptr, succ, reward, gamma, policy, values, active, live):  # type: ignore[no-untyped-def]
    """Exact values of a deterministic policy on deterministic dynamics: one pass over its graph.

    Every policy row must have exactly one outcome. Each state has one successor, so the
    policy graph is a forest hanging off terminal (or fixed) states plus cycles: values are
    filled back along each path from where it joins known values, and a cycle of length L gets
    ``sum_i gamma^i r_i / (1 - gamma^L)`` (at gamma = 1: 0 if every r_i is 0, else -inf or +inf).
    States not in ``active`` keep their value. O(len(active)) per column, on contiguous scratch (the walk jumps around
    the states, and a row of a [S, K] array is K values apart).
    """
    n_actions = reward.shape[1]
    n_states = values.shape[0]
    mark = np.zeros(n_states, dtype=np.int8)  # 0 fixed, 1 to do, 2 on the current path, 3 done
    path = np.empty(active.shape[0], dtype=np.int64)
    pos = np.zeros(n_states, dtype=np.int64)
    nxt_state = np.empty(n_states, dtype=np.int64)
    gain = np.empty(n_states)
    v = np.empty(n_states)
    for k in range(values.shape[1]):
        if not live[k]:
            continue
        g = gamma[k]
        for i in range(active.shape[0]):
            s = active[i]
            mark[s] = 1
            a = policy[s, k]
            nxt_state[s] = succ[indptr[s * n_actions + a]]
            gain[s] = reward[s, a, k]
        for i in range(active.shape[0]):
            s = active[i]
            if mark[s] != 1:
                continue
            n = 0
            while mark[s] == 1:
                mark[s] = 2
                pos[s] = n
                path[n] = s
                n += 1
                s = nxt_state[s]
            if mark[s] == 2:  # a cycle: path[pos[s]:n]
                start = pos[s]
                total = 0.0
                disc = 1.0
                idle = True
                for j in range(start, n):
                    total += disc * gain[path[j]]
                    disc *= g
                    idle = idle and gain[path[j]] == 0.0
                if disc < 1.0:
                    head = total / (1.0 - disc)
                elif idle:
                    head = 0.0  # a cycle that earns nothing on any move: staying on it is worth 0
                else:
                    head = -np.inf if total <= 0.0 else np.inf
                v[path[start]] = head
                nxt = head
                for j in range(n - 1, start, -1):
                    u = path[j]
                    nxt = gain[u] + g * nxt
                    v[u] = nxt
                for j in range(start, n):
                    mark[path[j]] = 3
                n = start
            if n > 0:
                nxt = values[s, k] if mark[s] == 0 else v[s]
                for j in range(n - 1, -1, -1):
                    u = path[j]
                    nxt = gain[u] + g * nxt
                    v[u] = nxt
                    mark[u] = 3
        for i in range(active.shape[0]):
            s = active[i]
            values[s, k] = v[s]
            mark[s] = 0
