"""Plain-numpy reference implementations of the kernels (slow, obviously correct).

Same arguments and layout as :mod:`mazeplan.solve._kernels.bellman` ([S, A, K] rewards, [S, K] values
and policies); the tests run both on generated MDPs and compare.
"""

from __future__ import annotations

import numpy as np

from mazeplan.mdp.compact import CompactMDP


def q_values(mdp: CompactMDP, values: np.ndarray) -> np.ndarray:
    """Q(s, a) = r(s, a) + gamma * sum_s' P(s' | s, a) V(s') for [S] values.  # [S, A]"""
    contrib = mdp.prob * values[mdp.succ]
    expect = np.add.reduceat(contrib, mdp.indptr[:-1]) if contrib.size else np.zeros(mdp.n_states * mdp.n_actions)
    expect = np.where(np.diff(mdp.indptr) > 0, expect, 0.0)
    return mdp.reward + mdp.gamma * expect.reshape(mdp.n_states, mdp.n_actions)


def _backup(indptr, succ, prob, r, g, values, s, a, n_actions, solved, greedy):  # type: ignore[no-untyped-def]
    row = s * n_actions + a
    t = succ[indptr[row]:indptr[row + 1]]
    p = prob[indptr[row]:indptr[row + 1]]
    own = float(p[t == s].sum())
    if not solved or (not greedy and 1.0 - g * own <= 1e-12):
        return r + g * float(np.dot(p, values[t]))
    acc = float(np.dot(p[t != s], values[t[t != s]]))
    denom = 1.0 - g * own
    return -np.inf if denom <= 1e-12 else (r + g * acc) / denom


def sweep_blocks(indptr, succ, prob, reward, gamma, values, policy, greedy, order, block_ptr, tol,  # type: ignore[no-untyped-def]
                 max_sweeps, solved, live, residuals, backups, sweeps):
    """Twin of :func:`mazeplan.solve._kernels.bellman.sweep_blocks`, one column and one state at a time."""
    n_actions = reward.shape[1]
    cap = residuals.shape[0]
    ok = np.ones(values.shape[1], dtype=bool)
    for k in np.flatnonzero(live):
        v = values[:, k]
        for b in range(len(block_ptr) - 1):
            block = order[block_ptr[b]:block_ptr[b + 1]]
            if block.size == 0:
                continue
            i, done = 0, False
            while i < max_sweeps:
                delta = 0.0
                for s in (block[::-1] if i % 2 == 1 else block):
                    acts = range(n_actions) if greedy else [policy[s, k]]
                    best = max(_backup(indptr, succ, prob, reward[s, a, k], gamma[k], v, s, a, n_actions, solved,
                                       greedy) for a in acts)
                    delta = max(delta, abs(best - v[s]))
                    v[s] = best
                backups[k] += block.size
                residuals[min(i, cap - 1), k] = max(residuals[min(i, cap - 1), k], delta)
                i += 1
                if delta < tol or (solved and block.size == 1):
                    done = True
                    break
            sweeps[k] = max(sweeps[k], i)
            ok[k] &= done
    return ok


def improve(indptr, succ, prob, reward, gamma, values, policy, order, tie_tol, tie_cap, live, changed,  # type: ignore[no-untyped-def]
            residual):
    """Twin of :func:`mazeplan.solve._kernels.bellman.improve`, vectorised per column."""
    n_states, n_actions = reward.shape[0], reward.shape[1]
    for k in np.flatnonzero(live):
        mdp = CompactMDP(indptr, succ, prob, np.ascontiguousarray(reward[:, :, k]), np.zeros(n_states, bool),
                         float(gamma[k]))
        q = q_values(mdp, values[:, k])[order]
        best = q.max(axis=1)
        residual[k] = float(np.abs(best - values[order, k]).max()) if order.size else 0.0
        tol = np.minimum(tie_tol * np.maximum(1.0, np.abs(best)), tie_cap)
        cur = policy[order, k]
        q_cur = np.where(cur >= 0, q[np.arange(order.size), np.clip(cur, 0, n_actions - 1)], -np.inf)
        replace = (cur < 0) | (q_cur < best - tol)
        new = np.where(replace, np.argmax(q >= (best - tol)[:, None], axis=1), cur)
        changed[k] = int(np.count_nonzero(new != cur))
        policy[order, k] = new


def evaluate_chain(indptr, succ, reward, gamma, policy, values, active, live):  # type: ignore[no-untyped-def]
    """Twin of :func:`mazeplan.solve._kernels.bellman.evaluate_chain`: a dense linear solve on the active states
    (-inf where the policy loops forever at gamma = 1)."""
    n_states, n_actions = reward.shape[0], reward.shape[1]
    for k in np.flatnonzero(live):
        g = float(gamma[k])
        act = np.asarray(active)
        nxt = succ[indptr[act * n_actions + policy[act, k]]]
        r = reward[act, policy[act, k], k]
        where = np.full(n_states, -1)
        where[act] = np.arange(act.size)
        inside = where[nxt] >= 0
        p = np.zeros((act.size, act.size))
        p[np.flatnonzero(inside), where[nxt[inside]]] = 1.0
        b = r + g * np.where(inside, 0.0, values[nxt, k])
        if g < 1.0:
            values[act, k] = np.linalg.solve(np.eye(act.size) - g * p, b)
            continue
        # gamma = 1: states whose chain reaches a fixed state get the path sum, the rest loop forever
        v = np.full(act.size, np.nan)
        for _ in range(act.size + 1):
            known = ~inside | ~np.isnan(v[np.where(inside, where[nxt], 0)])
            fresh = np.isnan(v) & known
            if not fresh.any():
                break
            v[fresh] = b[fresh] + np.where(inside[fresh], v[where[nxt[fresh]]] if fresh.any() else 0.0, 0.0)
        v[np.isnan(v)] = -np.inf
        values[act, k] = v


# Twins of mazeplan.solve._kernels.local: the per-cell grid store, each row ``width`` outcome slots.


def _edges(succ, prob, width, n_actions, rows):  # type: ignore[no-untyped-def]
    """(row's cell, outcome cell) of every positive outcome of the rows ``rows`` (global row indices)."""
    slots = (rows[:, None] * width + np.arange(width)).ravel()
    keep = prob[slots] > 0
    return np.repeat(rows // n_actions, width)[keep], succ[slots][keep].astype(np.int64)


def upstream(succ, prob, width, n_actions, n_cols, policy, inside, loose, seeds, mark):  # type: ignore[no-untyped-def]
    """Twin of :func:`mazeplan.solve._kernels.local.upstream`: backward reachability from ``seeds`` over the
    policy rows of ``inside`` cells and every row of ``loose`` ones, by repeated edge relaxation."""
    n, cells = inside.shape[0], np.arange(inside.shape[0])
    rows = np.concatenate([cells[inside] * n_actions + policy[inside],
                           (cells[loose][:, None] * n_actions + np.arange(n_actions)).ravel()])
    src, dst = _edges(succ, prob, width, n_actions, rows.astype(np.int64))
    reached = np.zeros(n, dtype=bool)
    reached[seeds] = True
    while True:
        new = reached[dst] & ~reached[src]
        if not new.any():
            return np.flatnonzero(reached)
        reached[src[new]] = True


def touching(succ, prob, width, n_actions, n_cols, inside, states, mark):  # type: ignore[no-untyped-def]
    """Twin of :func:`mazeplan.solve._kernels.local.touching`: the ``inside`` cells outside ``states`` with a
    positive outcome in them."""
    n = inside.shape[0]
    rows = (np.flatnonzero(inside)[:, None] * n_actions + np.arange(n_actions)).ravel()
    src, dst = _edges(succ, prob, width, n_actions, rows)
    member = np.zeros(n, dtype=bool)
    member[states] = True
    return np.unique(src[member[dst] & ~member[src]])


def certify(succ, prob, reward, gamma, width, n_actions, n_cols, values, policy, region, in_region, loose,  # type: ignore[no-untyped-def]
            tie_tol, tie_cap):
    """Twin of :func:`mazeplan.solve._kernels.local.certify`: sweeps over the region until no state is added
    (the set is the least fixed point, so it is the kernel's whatever the order; the actions may differ
    among those that qualify). Returns the certified states ascending."""
    out = []
    while True:
        added = False
        for s in region[in_region[region] & ~loose[region]]:
            margin = min(tie_tol * max(1.0, abs(values[s, 0])), tie_cap)
            for a in [int(policy[s, 0])] + [b for b in range(n_actions) if b != policy[s, 0]]:
                slots = np.arange((s * n_actions + a) * width, (s * n_actions + a + 1) * width)
                slots = slots[prob[slots] > 0]
                t, p = succ[slots], prob[slots]
                other = t != s
                if in_region[t[other]].any() or 1.0 - gamma * p[~other].sum() <= 1e-12:
                    continue
                v = (reward[s, a] + gamma * np.dot(p[other], values[t[other], 0])) / (1.0 - gamma * p[~other].sum())
                if abs(v - values[s, 0]) <= margin:
                    in_region[s], policy[s, 0], added = False, a, True
                    out.append(s)
                    break
        if not added:
            return np.array(sorted(out), dtype=np.int64)
