"""Compiled kernels of exact evaluation by the policy's own structure (numba, cached on disk).

A deterministic policy on a compact MDP induces a graph: each state points to the outcomes of
its chosen action. Its strongly connected blocks, in topological order from the terminal states,
can be evaluated one after the other, each from the exact values of the blocks below it: a block
of one state in closed form (its self-loop divided out), a small block by a dense solve, a large
one by a sparse factorization (done in Python, :mod:`mazeplan.solve._engine.structured`).

Arrays as in :mod:`mazeplan._kernels.bellman`: ``reward`` [S, A, K], ``values`` and ``policy``
[S, K], column ``k``; ``inside`` [S] bool marks the states being evaluated (the others keep
their values and act as boundary values).
"""

from __future__ import annotations

import numpy as np

from mazeplan._kernels.blocks_np import state_ids
from mazeplan.jitcache import njit

#: Below this, 1 - gamma * p(self) counts as zero: the action surely stays put forever.
_SURE_LOOP = 1e-12


def strong_components(indptr, succ, row_ok, inside, roots, n_actions):  # type: ignore[no-untyped-def]
    """Tarjan's strongly connected components of the graph on ``inside`` states whose edges are the
    outcomes of ``row_ok`` rows [S * A] (roots tried in ``roots`` order). Returns component ids [S],
    -1 off ``inside``, numbered so that a component only has edges into itself and into smaller ids."""
    none = np.zeros((1, 1))
    comp, _, _ = tarjan(indptr, succ, none[0], none[:, :, None], none[0], none, np.zeros((1, 1), dtype=np.int64),
                        -1, row_ok, inside, roots, n_actions, 0, state_ids(inside.shape[0], 1), none, none,
                        np.zeros((2, 1), dtype=np.int64))
    return comp


@njit(cache=True, nogil=True)
def tarjan(indptr, succ, prob, reward, gamma, values, policy, k, row_ok, inside, roots, n_actions,  # type: ignore[no-untyped-def]
           dense_max, local, matrix, rhs, profile):
    """Tarjan's strongly connected components (iterative, roots tried in ``roots`` order) of a graph on
    ``inside`` states: column ``k``'s policy graph, each block evaluated exactly as Tarjan emits it
    (every block it leads to was emitted, and evaluated, before it); or, with ``k = -1``, the graph
    of the outcomes of the ``row_ok`` rows [S * A]. Nothing is evaluated if ``k = -1`` or
    ``dense_max = 0``.

    Evaluation stops at the first block of more than ``dense_max`` states (left, with every
    block after it, to one sparse solve); later blocks are only numbered. Returns (component id
    [S], -1 off ``inside``, numbered so that a component only has edges into itself and into
    smaller ids; the number of components; the id of the first block left unevaluated, the
    number of components if none).

    ``local`` is [S] int32 (int64 past 2**31 states) scratch filled with -1 (left so); the
    component ids have its dtype. ``matrix`` [dense_max, dense_max],
    ``rhs`` [2, dense_max] and ``profile`` [2, dense_max] int64 are scratch. A block with no way
    out at gamma = 1 (no outcome leaves it) gets -inf, as does a state that surely stays put, unless
    it earns nothing: then 0 (staying there forever is worth 0).
    """
    n_states = inside.shape[0]
    ids = local.dtype  # int32 below 2**31 states: a third less memory at 16 M cells
    index = np.full(n_states, -1, dtype=ids)
    low = np.zeros(n_states, dtype=ids)
    onstack = np.zeros(n_states, dtype=np.bool_)
    stack = np.empty(roots.shape[0], dtype=ids)
    comp = np.full(n_states, -1, dtype=ids)
    f_node = np.empty(roots.shape[0], dtype=ids)
    f_edge = np.empty(roots.shape[0], dtype=np.int64)
    f_row = np.empty(roots.shape[0], dtype=np.int64)
    by_policy = k >= 0
    counter = 0
    sp = 0
    n_comp = 0
    pending = -1 if by_policy and dense_max > 0 else 0
    for i in range(roots.shape[0]):
        w = roots[i]
        if index[w] >= 0 or not inside[w]:
            continue
        depth = -1
        while True:
            if w >= 0:  # push w
                depth += 1
                f_node[depth] = w
                f_row[depth] = w * n_actions + (policy[w, k] if by_policy else 0)
                f_edge[depth] = indptr[f_row[depth]]
                index[w] = counter
                low[w] = counter
                counter += 1
                stack[sp] = w
                sp += 1
                onstack[w] = True
                w = -1
            v = f_node[depth]
            e = f_edge[depth]
            r = f_row[depth]
            end = indptr[r + 1] if by_policy else indptr[(v + 1) * n_actions]
            while e < end:
                if not by_policy:
                    while e >= indptr[r + 1]:
                        r += 1
                    if not row_ok[r]:
                        e = indptr[r + 1]
                        continue
                t = succ[e]
                e += 1
                if not inside[t]:
                    continue
                if index[t] < 0:
                    f_edge[depth] = e
                    f_row[depth] = r
                    w = t
                    break
                if onstack[t] and index[t] < low[v]:
                    low[v] = index[t]
            if w >= 0:
                continue
            if low[v] == index[v]:
                top = sp
                while True:
                    sp -= 1
                    x = stack[sp]
                    onstack[x] = False
                    comp[x] = n_comp
                    if x == v:
                        break
                if pending < 0:
                    if top - sp == 1:
                        values[v, k] = _single(indptr, succ, prob, reward, gamma[k], values, policy, k, v, n_actions)
                    elif top - sp > dense_max:
                        pending = n_comp
                    else:
                        stack[sp:top].sort()  # memory order: nearly banded
                        _evaluate_block(indptr, succ, prob, reward, gamma[k], values, policy, k, stack, sp, top,
                                        local, matrix, rhs, profile)
                n_comp += 1
            depth -= 1
            if depth < 0:
                break
            parent = f_node[depth]
            if low[v] < low[parent]:
                low[parent] = low[v]
    return comp, n_comp, n_comp if pending < 0 else pending


@njit(cache=True, inline="always")
def _single(indptr, succ, prob, reward, g, values, policy, k, s, n_actions):  # type: ignore[no-untyped-def]
    """Exact value of a state whose successors other than itself are known (its self-loop divided out)."""
    a = policy[s, k]
    row = s * n_actions + a
    acc = 0.0
    leave = 0.0
    for e in range(indptr[row], indptr[row + 1]):
        t = succ[e]
        if t != s:
            acc += prob[e] * values[t, k]
            leave += prob[e]
    denom = (1.0 - g) + g * leave  # 1 - g p(self) without the cancellation
    if denom <= _SURE_LOOP:  # stays put forever: worth 0 if it earns nothing, else -inf
        return 0.0 if reward[s, a, k] == 0.0 else -np.inf
    return (reward[s, a, k] + g * acc) / denom


@njit(cache=True, nogil=True)
def _evaluate_block(indptr, succ, prob, reward, g, values, policy, k, members, lo, hi, local, matrix,  # type: ignore[no-untyped-def]
                    rhs, profile):
    """Exact values of one block whose successors outside it are known: closed form for one
    state, else Gaussian elimination on (I - g P_BB) (an M-matrix: no pivoting needed)."""
    n_actions = reward.shape[1]
    n = hi - lo
    if n == 1:
        values[members[lo], k] = _single(indptr, succ, prob, reward, g, values, policy, k, members[lo], n_actions)
        return
    for i in range(n):
        local[members[lo + i]] = i
    exit_mass = 0.0
    idle = True  # every reward of the block is 0
    last = profile[0]  # last nonzero column of each row
    lowest = profile[1]  # last nonzero row of each column
    b = rhs[0]
    leak = rhs[1]  # row sums of (I - g P_BB): (1 - g) + g * (mass leaving the block)
    for i in range(n):
        last[i] = i
        lowest[i] = i
    for i in range(n):
        s = members[lo + i]
        a = policy[s, k]
        row = s * n_actions + a
        for j in range(n):
            matrix[i, j] = 0.0
        acc = reward[s, a, k]
        idle = idle and acc == 0.0
        out = 0.0
        for e in range(indptr[row], indptr[row + 1]):
            t = succ[e]
            j = local[t]
            if j == i:
                continue  # the self-loop is in the row sum: the diagonal is rebuilt from it
            if j >= 0:
                matrix[i, j] -= g * prob[e]
                last[i] = max(last[i], j)
                lowest[j] = max(lowest[j], i)
            else:
                acc += g * prob[e] * values[t, k]
                out += prob[e]
        b[i] = acc
        leak[i] = (1.0 - g) + g * out
        exit_mass += out
    for i in range(n):
        local[members[lo + i]] = -1
    if g >= 1.0 and exit_mass <= _SURE_LOOP:  # closed: worth 0 if it earns nothing, else -inf
        for i in range(n):
            values[members[lo + i], k] = 0.0 if idle else -np.inf
        return
    _skyline_solve(matrix, rhs, n, profile)
    for i in range(n):
        values[members[lo + i], k] = b[i]


@njit(cache=True, inline="always")
def _skyline_solve(matrix, rhs, n, profile):  # type: ignore[no-untyped-def]
    """Solve ``(I - g P_BB) x = rhs[0, :n]`` in place (x in ``rhs[0]``) by Gaussian elimination without
    pivoting, skipping the zeros outside each row's and column's profile: a block in memory order
    is nearly banded, so this costs about n * band^2. ``matrix[:n, :n]`` holds the off-diagonal
    entries (<= 0), ``rhs[1, :n]`` the row sums (>= 0; overwritten); ``profile`` each row's last
    nonzero column and each column's last nonzero row.

    The diagonal is never updated by subtraction: each pivot is rebuilt as its row's sum minus its
    off-diagonal entries, and the row sums are updated instead (sums of nonnegative terms; Grassmann,
    Taksar and Heyman 1985, Alfa, Xue and Ye 2002). So the factors are accurate entry by entry however
    close to singular the block is (gamma = 1, a block left with tiny probability), and with rewards
    of one sign so are the values: plain elimination loses about the condition number times the
    machine epsilon there (a 51-state block with condition 1e10: 2.6e-7 relative).
    """
    last = profile[0]
    lowest = profile[1]
    b = rhs[0]
    leak = rhs[1]
    for c in range(n):  # forward elimination
        end = last[c]
        piv = leak[c]
        for j in range(c + 1, end + 1):
            piv -= matrix[c, j]
        matrix[c, c] = piv
        for i in range(c + 1, lowest[c] + 1):
            f = matrix[i, c] / piv
            if f == 0.0:
                continue
            for j in range(c + 1, end + 1):
                if j != i:
                    matrix[i, j] -= f * matrix[c, j]
            b[i] -= f * b[c]
            leak[i] -= f * leak[c]
            if end > last[i]:
                last[i] = end
            for j in range(c + 1, end + 1):
                if i > lowest[j]:
                    lowest[j] = i
    for i in range(n - 1, -1, -1):  # back substitution
        acc = b[i]
        for j in range(i + 1, last[i] + 1):
            acc -= matrix[i, j] * b[j]
        b[i] = acc / matrix[i, i]


@njit(cache=True, nogil=True)
def block_system(indptr, succ, prob, reward, gamma, values, policy, k, states, local):  # type: ignore[no-untyped-def]
    """The linear system (I - gamma P_BB) v_B = r_B + gamma P_B,out v_out of column ``k``'s policy
    on the block ``states`` (local numbering = position in ``states``), as CSR arrays.

    ``local`` is [S] int64 scratch filled with -1 (left so). Returns (indptr [n + 1], indices,
    data, rhs [n], exit mass: the probability summed over outcomes that leave the block).
    """
    n_actions = reward.shape[1]
    g = gamma[k]
    n = states.shape[0]
    for i in range(n):
        local[states[i]] = i
    nnz = 0
    for i in range(n):
        s = states[i]
        row = s * n_actions + policy[s, k]
        nnz += indptr[row + 1] - indptr[row] + 1
    ptr = np.zeros(n + 1, dtype=np.int64)
    idx = np.empty(nnz, dtype=np.int32)
    data = np.empty(nnz)
    rhs = np.empty(n)
    exit_mass = 0.0
    pos = 0
    for i in range(n):
        s = states[i]
        a = policy[s, k]
        row = s * n_actions + a
        acc = reward[s, a, k]
        leave = 0.0
        for e in range(indptr[row], indptr[row + 1]):
            t = succ[e]
            j = local[t]
            if j == i:
                continue
            leave += prob[e]
            if j >= 0:
                idx[pos] = j
                data[pos] = -g * prob[e]
                pos += 1
            else:
                acc += g * prob[e] * values[t, k]
                exit_mass += prob[e]
        idx[pos] = i
        data[pos] = (1.0 - g) + g * leave  # 1 - g p(self) without the cancellation
        pos += 1
        ptr[i + 1] = pos
        rhs[i] = acc
    for i in range(n):
        local[states[i]] = -1
    return ptr, idx[:pos], data[:pos], rhs, exit_mass


@njit(cache=True, nogil=True)
def policy_subsystem(indptr, succ, prob, reward, gamma, values, policy, k, states):  # type: ignore[no-untyped-def]
    """Column ``k``'s policy on ``states`` (ascending) as a one-action MDP of n + 1 states: state i is
    ``states[i]``, and state n, with no outcomes, stands for everything outside, its probability summed
    per row and its values folded into the row's reward (r + gamma sum p v_out). Evaluating that MDP
    with state n held at 0 gives the values on ``states`` with the others held fixed, in O(nnz log n)
    and nothing of size S. Returns (indptr [n + 2], succ, prob, reward [n + 1])."""
    n_actions = reward.shape[1]
    g = gamma[k]
    n = states.shape[0]
    nnz = 0
    for i in range(n):
        row = states[i] * n_actions + policy[states[i], k]
        nnz += indptr[row + 1] - indptr[row]
    ptr = np.zeros(n + 2, dtype=np.int64)
    idx = np.empty(nnz, dtype=succ.dtype)
    p = np.empty(nnz)
    r = np.zeros(n + 1)
    pos = 0
    for i in range(n):
        s = states[i]
        a = policy[s, k]
        row = s * n_actions + a
        acc = 0.0
        out = 0.0
        for e in range(indptr[row], indptr[row + 1]):
            t = succ[e]
            j = np.searchsorted(states, t)
            if j < n and states[j] == t:
                idx[pos] = j
                p[pos] = prob[e]
                pos += 1
            else:
                acc += prob[e] * values[t, k]
                out += prob[e]
        if out > 0.0:
            idx[pos] = n
            p[pos] = out
            pos += 1
        r[i] = reward[s, a, k] + g * acc
        ptr[i + 1] = pos
    ptr[n + 1] = pos
    return ptr, idx[:pos], p[:pos], r
