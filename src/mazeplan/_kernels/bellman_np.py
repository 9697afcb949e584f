"""Numpy twins of :mod:`mazeplan._kernels.bellman` (same arguments, same results; no numba).

Gauss-Seidel sweeps and the walk along a deterministic policy's graph are sequential: here over
Python lists, in the compiled kernels' order and arithmetic; the improvement is vectorised.
:func:`q_values` is the plain Q-value formula the tests check the solvers with.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from mazeplan._kernels.upstream_np import gather

#: Below this, 1 - gamma * p(self) counts as zero: the action surely stays put forever.
_SURE_LOOP = 1e-12


def q_values(mdp: Any, values: np.ndarray) -> np.ndarray:
    """Q(s, a) = r(s, a) + gamma * sum_s' P(s' | s, a) V(s') for [S] values of a
    :class:`~mazeplan.mdp.compact.CompactMDP` (the kernels' floor is below the models').  # [S, A]"""
    contrib = mdp.prob * values[mdp.succ]
    expect = np.add.reduceat(contrib, mdp.indptr[:-1]) if contrib.size else np.zeros(mdp.n_states * mdp.n_actions)
    expect = np.where(np.diff(mdp.indptr) > 0, expect, 0.0)
    return mdp.reward + mdp.gamma * expect.reshape(mdp.n_states, mdp.n_actions)


def _backup(ptr, out, pr, v, r, g, s, row, solved, greedy):  # type: ignore[no-untyped-def]
    """One backup, as :func:`mazeplan._kernels.bellman._backup` (same order of additions)."""
    acc = own = 0.0
    for e in range(ptr[row], ptr[row + 1]):
        t = out[e]
        if solved and t == s:
            own += pr[e]
        else:
            acc += pr[e] * v[t]
    if not solved:
        return r + g * acc
    denom = 1.0 - g * own
    if not greedy and denom <= _SURE_LOOP:
        return r + g * (acc + own * v[s])
    if denom <= _SURE_LOOP:  # stays put forever: worth 0 if it earns nothing (a place to rest), else -inf
        return 0.0 if r == 0.0 else -np.inf
    return (r + g * acc) / denom


def sweep_blocks(indptr, succ, prob, reward, gamma, values, policy, greedy, order, block_ptr, tol,  # type: ignore[no-untyped-def]
                 max_sweeps, solved, live, residuals, backups, sweeps):
    """Twin of :func:`mazeplan._kernels.bellman.sweep_blocks`, one column at a time."""
    n_actions = reward.shape[1]
    cap = residuals.shape[0]
    ok = np.ones(values.shape[1], dtype=bool)
    ptr, out, pr = indptr.tolist(), succ.tolist(), prob.tolist()
    states = order.tolist()
    bounds = block_ptr.tolist()
    for k in np.flatnonzero(live).tolist():
        v = values[:, k].tolist()
        r = reward[:, :, k].tolist()
        act = policy[:, k].tolist()
        g = float(gamma[k])
        for b in range(len(bounds) - 1):
            block = states[bounds[b]:bounds[b + 1]]
            if not block:
                continue
            i, done = 0, False
            while i < max_sweeps:
                delta = 0.0
                for s in (block[::-1] if i % 2 == 1 else block):
                    base = s * n_actions
                    if greedy:
                        best = -np.inf
                        for a in range(n_actions):
                            q = _backup(ptr, out, pr, v, r[s][a], g, s, base + a, solved, True)
                            if q > best:
                                best = q
                    else:
                        best = _backup(ptr, out, pr, v, r[s][act[s]], g, s, base + act[s], solved, False)
                    d = abs(best - v[s])
                    if d > delta:
                        delta = d
                    v[s] = best
                backups[k] += len(block)
                slot = min(i, cap - 1)
                residuals[slot, k] = max(residuals[slot, k], delta)
                i += 1
                if delta < tol or (solved and len(block) == 1):
                    done = True
                    break
            sweeps[k] = max(sweeps[k], i)
            ok[k] &= done
        values[:, k] = v
    return ok


def improve(indptr, succ, prob, reward, gamma, values, policy, order, tie_tol, tie_cap, live, changed,  # type: ignore[no-untyped-def]
            residual):
    """Twin of :func:`mazeplan._kernels.bellman.improve`, vectorised per column."""
    n_actions = reward.shape[1]
    order = np.asarray(order, dtype=np.int64)
    rows = (order[:, None] * n_actions + np.arange(n_actions)).ravel()
    edges = gather(indptr, np.arange(succ.shape[0]), rows)
    owner = np.repeat(np.arange(rows.size), (indptr[rows + 1] - indptr[rows]).astype(np.int64))
    for k in np.flatnonzero(live):
        expect = np.zeros(rows.size)
        np.add.at(expect, owner, prob[edges] * values[succ[edges], k])
        q = reward[order, :, k] + gamma[k] * expect.reshape(order.size, n_actions)
        best = q.max(axis=1) if order.size else np.zeros(0)
        residual[k] = float(np.abs(best - values[order, k]).max(initial=0.0))
        tol = np.minimum(tie_tol * np.maximum(1.0, np.abs(best)), tie_cap)
        cur = policy[order, k]
        q_cur = np.where(cur >= 0, q[np.arange(order.size), np.clip(cur, 0, n_actions - 1)], -np.inf)
        replace = (cur < 0) | (q_cur < best - tol)
        new = np.where(replace, np.argmax(q >= (best - tol)[:, None], axis=1), cur)
        changed[k] = int(np.count_nonzero(new != cur))
        policy[order, k] = new


def evaluate_chain(indptr, succ, reward, gamma, policy, values, active, live):  # type: ignore[no-untyped-def]
    """Twin of :func:`mazeplan._kernels.bellman.evaluate_chain`: the same walk, over Python lists."""
    n_actions = reward.shape[1]
    act = active.tolist()
    for k in np.flatnonzero(live).tolist():
        g = float(gamma[k])
        a = policy[active, k]
        nxt = dict(zip(act, succ[indptr[active * n_actions + a]].tolist()))
        gain = dict(zip(act, reward[active, a, k].tolist()))
        mark = dict.fromkeys(act, 1)  # absent: fixed; 1 to do, 2 on the current path, 3 done
        known = values[:, k]
        v: dict[int, float] = {}
        for s in act:
            if mark[s] != 1:
                continue
            path: list[int] = []
            pos: dict[int, int] = {}
            while mark.get(s, 0) == 1:
                mark[s] = 2
                pos[s] = len(path)
                path.append(s)
                s = nxt[s]
            if mark.get(s, 0) == 2:  # a cycle: path[pos[s]:]
                start = pos[s]
                total, disc, idle = 0.0, 1.0, True
                for u in path[start:]:
                    total += disc * gain[u]
                    disc *= g
                    idle = idle and gain[u] == 0.0
                if disc < 1.0:
                    head = total / (1.0 - disc)
                elif idle:
                    head = 0.0  # a cycle that earns nothing on any move: staying on it is worth 0
                else:
                    head = -np.inf if total <= 0.0 else np.inf
                v[path[start]] = nxt_v = head
                for u in path[:start:-1]:
                    nxt_v = gain[u] + g * nxt_v
                    v[u] = nxt_v
                for u in path[start:]:
                    mark[u] = 3
                del path[start:]
            if path:
                nxt_v = float(known[s]) if mark.get(s, 0) == 0 else v[s]
                for u in path[::-1]:
                    nxt_v = gain[u] + g * nxt_v
                    v[u] = nxt_v
                    mark[u] = 3
        values[active, k] = [v[s] for s in act]
