"""Numpy twins of :mod:`mazeplan._kernels.blocks` (same arguments, same results; no numba).

Tarjan's search is sequential: here over Python lists, in the compiled kernel's order (so the
component ids are the same); a block is evaluated by the compiled kernel's elimination (pivots
rebuilt from row sums, accurate on nearly singular blocks) on a dense numpy matrix, in sorted order
instead of the stack's.
"""

from __future__ import annotations

import numpy as np

#: Below this, 1 - gamma * p(self) counts as zero: the action surely stays put forever.
_SURE_LOOP = 1e-12


def state_ids(n_states: int, size: int) -> np.ndarray:
    """[size] scratch of -1 in the dtype that holds a state index: int32 below 2**31 states."""
    return np.full(size, -1, dtype=np.int32 if n_states < 2**31 - 1 else np.int64)


def strong_components(indptr, succ, row_ok, inside, roots, n_actions):  # type: ignore[no-untyped-def]
    """Twin of :func:`mazeplan._kernels.blocks.strong_components`."""
    comp, _, _ = tarjan(indptr, succ, None, None, None, None, None, -1, row_ok, inside, roots, n_actions, 0,
                        state_ids(inside.shape[0], 1), None, None, None)
    return comp


def tarjan(indptr, succ, prob, reward, gamma, values, policy, k, row_ok, inside, roots, n_actions,  # type: ignore[no-untyped-def]
           dense_max, local, matrix, rhs, profile):
    """Twin of :func:`mazeplan._kernels.blocks.tarjan` (``matrix``, ``rhs``, ``profile`` unused)."""
    n_states = inside.shape[0]
    by_policy = k >= 0
    adj_ptr, adj = _graph(indptr, succ, policy[:, k] if by_policy else None, row_ok, inside, n_actions)
    ins = inside.tolist()
    index = [-1] * n_states
    low = [0] * n_states
    onstack = [False] * n_states
    comp = [-1] * n_states
    stack: list[int] = []
    counter = n_comp = 0
    pending = -1 if by_policy and dense_max > 0 else 0
    if pending < 0:  # the kernel evaluates: lists of what a single state's closed form reads
        ptr, out, pr = indptr.tolist(), succ.tolist(), prob.tolist()
        act = policy[:, k].tolist()
        vk = values[:, k].tolist()
        gain = reward[np.arange(n_states), policy[:, k], k].tolist()
        g = float(gamma[k])
    for w in roots.tolist():
        if index[w] >= 0 or not ins[w]:
            continue
        index[w] = low[w] = counter
        counter += 1
        stack.append(w)
        onstack[w] = True
        f_node, f_edge = [w], [adj_ptr[w]]
        while f_node:
            v = f_node[-1]
            e, end = f_edge[-1], adj_ptr[v + 1]
            while e < end:
                t = adj[e]
                e += 1
                if index[t] < 0:
                    f_edge[-1] = e
                    index[t] = low[t] = counter
                    counter += 1
                    stack.append(t)
                    onstack[t] = True
                    f_node.append(t)
                    f_edge.append(adj_ptr[t])
                    break
                if onstack[t] and index[t] < low[v]:
                    low[v] = index[t]
            else:
                f_node.pop()
                f_edge.pop()
                if low[v] == index[v]:
                    members = []
                    while True:
                        x = stack.pop()
                        onstack[x] = False
                        comp[x] = n_comp
                        members.append(x)
                        if x == v:
                            break
                    if pending < 0 and len(members) > dense_max:
                        pending = n_comp
                    elif pending < 0 and len(members) == 1:
                        vk[v] = values[v, k] = _single(ptr, out, pr, vk, gain[v], g, v, v * n_actions + act[v])
                    elif pending < 0:
                        block = np.array(sorted(members), dtype=np.int64)
                        values[block, k] = _block_values(indptr, succ, prob, reward[:, :, k], g, values[:, k],
                                                         policy[:, k], block, n_actions)
                        for x, y in zip(block.tolist(), values[block, k].tolist()):
                            vk[x] = y
                    n_comp += 1
                if f_node and low[v] < low[f_node[-1]]:
                    low[f_node[-1]] = low[v]
    ids = np.array(comp, dtype=local.dtype)
    return ids, n_comp, n_comp if pending < 0 else pending


def _graph(indptr, succ, act, row_ok, inside, n_actions):  # type: ignore[no-untyped-def]
    """(ptr, targets) as lists: the edges of each state that :func:`tarjan` follows, in its order, into
    ``inside`` states only: the outcomes of the action ``act[s]``, or (``act`` None) of every ``row_ok`` row."""
    n_states = inside.shape[0]
    if act is not None:
        rows = np.arange(n_states) * n_actions + np.where(inside, act, 0)
        count = (indptr[rows + 1] - indptr[rows]).astype(np.int64)
        owner = np.repeat(np.arange(n_states), count)
        start = np.repeat(indptr[rows] - np.concatenate(([0], np.cumsum(count)[:-1])), count)
        targets = succ[start + np.arange(owner.size)]
    else:
        row_of = np.repeat(np.arange(indptr.shape[0] - 1), np.diff(indptr))
        keep = row_ok[row_of]
        owner, targets = row_of[keep] // n_actions, succ[keep]
    keep = inside[owner] & inside[targets]
    owner, targets = owner[keep], targets[keep]
    ptr = np.concatenate(([0], np.cumsum(np.bincount(owner, minlength=n_states))))
    return ptr.tolist(), targets.tolist()


def _single(ptr, out, pr, v, r, g, s, row):  # type: ignore[no-untyped-def]
    """Exact value of a state whose successors other than itself are known (its self-loop divided out)."""
    acc = leave = 0.0
    for e in range(ptr[row], ptr[row + 1]):
        t = out[e]
        if t != s:
            acc += pr[e] * v[t]
            leave += pr[e]
    denom = (1.0 - g) + g * leave
    if denom <= _SURE_LOOP:  # stays put forever: worth 0 if it earns nothing, else -inf
        return 0.0 if r == 0.0 else -np.inf
    return (r + g * acc) / denom


def _block_values(indptr, succ, prob, reward, g, values, policy, members, n_actions):  # type: ignore[no-untyped-def]
    """Exact values of one block whose successors outside it are known: (I - g P_BB) x = b by
    :func:`_gth_solve`, as the compiled kernel's elimination."""
    n = members.size
    where = np.full(values.shape[0], -1)
    where[members] = np.arange(n)
    rows = members * n_actions + policy[members]
    lo, hi = indptr[rows], indptr[rows + 1]
    owner = np.repeat(np.arange(n), hi - lo)
    edge = np.concatenate([np.arange(a, b) for a, b in zip(lo.tolist(), hi.tolist())]).astype(np.int64)
    t, p = succ[edge], prob[edge]
    j = where[t]
    away = j < 0
    off = ~away & (j != owner)  # the self-loop is in the row sum, not in the matrix
    matrix = np.zeros((n, n))
    np.add.at(matrix, (owner[off], j[off]), -g * p[off])
    b = reward[members, policy[members]].astype(float)
    idle = not b.any()  # every reward of the block is 0
    np.add.at(b, owner[away], g * p[away] * values[t[away]])
    out = np.zeros(n)
    np.add.at(out, owner[away], p[away])
    if g >= 1.0 and out.sum() <= _SURE_LOOP:  # closed: worth 0 if it earns nothing, else -inf
        return np.zeros(n) if idle else np.full(n, -np.inf)
    return _gth_solve(matrix, (1.0 - g) + g * out, b)


def _gth_solve(off: np.ndarray, leak: np.ndarray, b: np.ndarray) -> np.ndarray:
    """x with (D + off) x = b, where ``off`` holds the off-diagonal entries (<= 0) and the row sums of
    D + off are ``leak`` (>= 0): Gaussian elimination without pivoting whose pivots are rebuilt from
    the row sums, updated as a right-hand side (Grassmann, Taksar and Heyman 1985), so they are
    sums of nonnegative terms, accurate however close to singular the block (the compiled kernel's
    ``_skyline_solve``, dense)."""
    m, leak, b = off.copy(), leak.astype(float), b.astype(float)
    n = b.size
    piv = np.empty(n)
    for c in range(n):
        piv[c] = leak[c] - m[c, c + 1:].sum()
        f = m[c + 1:, c] / piv[c]
        m[c + 1:, c + 1:] -= np.outer(f, m[c, c + 1:])  # the diagonal is never read: rebuilt from the sums
        b[c + 1:] -= f * b[c]
        leak[c + 1:] -= f * leak[c]
    x = np.empty(n)
    for i in range(n - 1, -1, -1):
        x[i] = (b[i] - m[i, i + 1:] @ x[i + 1:]) / piv[i]
    return x


def block_system(indptr, succ, prob, reward, gamma, values, policy, k, states, local):  # type: ignore[no-untyped-def]
    """Twin of :func:`mazeplan._kernels.blocks.block_system` (the same CSR arrays, in the same order)."""
    g = gamma[k]
    n = states.shape[0]
    where = np.full(reward.shape[0], -1, dtype=np.int64)
    where[states] = np.arange(n)
    rows = states * reward.shape[1] + policy[states, k]
    lo, hi = indptr[rows], indptr[rows + 1]
    owner = np.repeat(np.arange(n), hi - lo)
    edge = np.concatenate([np.arange(a, b) for a, b in zip(lo.tolist(), hi.tolist())] or [np.zeros(0, int)])
    t, p = succ[edge], prob[edge]
    j = where[t]
    self_loop = j == owner
    into = (j >= 0) & ~self_loop
    away = j < 0
    rhs = reward[states, policy[states, k], k].astype(float)
    np.add.at(rhs, owner[away], g * p[away] * values[t[away], k])
    leave = np.zeros(n)
    np.add.at(leave, owner[~self_loop], p[~self_loop])
    # each row: its entries inside the block in outcome order, then the diagonal
    idx = np.concatenate((j[into], np.arange(n))).astype(np.int32)
    data = np.concatenate((-g * p[into], (1.0 - g) + g * leave))
    row = np.concatenate((owner[into], np.arange(n)))
    pos = np.argsort(row, kind="stable")
    ptr = np.concatenate(([0], np.cumsum(np.bincount(row, minlength=n)))).astype(np.int64)
    return ptr, idx[pos], data[pos], rhs, float(p[away].sum())


def policy_subsystem(indptr, succ, prob, reward, gamma, values, policy, k, states):  # type: ignore[no-untyped-def]
    """Twin of :func:`mazeplan._kernels.blocks.policy_subsystem` (the same arrays, in the same order)."""
    n_actions = reward.shape[1]
    g = gamma[k]
    n = states.shape[0]
    act = policy[states, k]
    rows = states * n_actions + act
    lo, hi = indptr[rows].astype(np.int64), indptr[rows + 1].astype(np.int64)
    owner = np.repeat(np.arange(n), hi - lo)
    edge = (np.repeat(lo - np.concatenate(([0], np.cumsum(hi - lo)[:-1])), hi - lo) + np.arange(owner.size)
            if owner.size else np.zeros(0, dtype=np.int64))
    t, p = succ[edge], prob[edge]
    j = np.minimum(np.searchsorted(states, t), max(n - 1, 0))
    into = (states[j] == t) if n else np.zeros(0, dtype=bool)
    acc = np.zeros(n)
    out = np.zeros(n)
    for i, e in zip(owner[~into].tolist(), np.flatnonzero(~into).tolist()):  # in outcome order, as the kernel adds
        acc[i] += p[e] * values[t[e], k]
        out[i] += p[e]
    leaves = out > 0.0
    # each row: its outcomes inside in order, then one outcome to state n for the mass leaving
    key = np.concatenate((owner[into], np.flatnonzero(leaves)))
    pos = np.argsort(key, kind="stable")
    idx = np.concatenate((j[into], np.full(int(leaves.sum()), n))).astype(succ.dtype)[pos]
    pr = np.concatenate((p[into], out[leaves]))[pos]
    ptr = np.zeros(n + 2, dtype=np.int64)
    ptr[1:n + 1] = np.cumsum(np.bincount(key, minlength=n))
    ptr[n + 1] = ptr[n]
    r = np.zeros(n + 1)
    r[:n] = reward[states, act, k] + g * acc
    return ptr, idx, pr, r
