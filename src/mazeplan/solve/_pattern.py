"""Compiled kernels of :mod:`mazeplan.solve.factored`: one sparsity pattern for every policy's system.

The system (I - gamma P_pi) v = r_pi on a state set, in the local numbering ``local[s]`` (-1 off
the set), has in row i the diagonal and the outcomes of the chosen action that stay in the set;
the union over actions of those outcomes, with the diagonal, holds every policy's rows.
"""

from __future__ import annotations

import numpy as np

from mazeplan.jitcache import njit


@njit(cache=True)
def union_pattern(indptr, succ, states, local, n_actions):  # type: ignore[no-untyped-def]
    """(rows, cols) of the union pattern, duplicates included (local numbering).  # [m], [m]"""
    m = states.shape[0]
    for i in range(states.shape[0]):
        s = states[i]
        m += indptr[(s + 1) * n_actions] - indptr[s * n_actions]
    rows = np.empty(m, dtype=np.int32)
    cols = np.empty(m, dtype=np.int32)
    pos = 0
    for i in range(states.shape[0]):
        s = states[i]
        rows[pos] = i
        cols[pos] = i
        pos += 1
        for e in range(indptr[s * n_actions], indptr[(s + 1) * n_actions]):
            j = local[succ[e]]
            if j >= 0:
                rows[pos] = i
                cols[pos] = j
                pos += 1
    return rows[:pos], cols[:pos]


@njit(cache=True)
def pattern_slots(indptr, succ, states, local, n_actions, ptr, indices):  # type: ignore[no-untyped-def]
    """Where each entry goes in the pattern's data (CSR ``ptr``, sorted ``indices``): for each
    outcome e of the states' rows, -1 if it leaves the set (or elsewhere); and each row's diagonal.
    Returns ([nnz] int64, [n] int64)."""
    slot = np.full(succ.shape[0], -1, dtype=np.int64)
    diag = np.empty(states.shape[0], dtype=np.int64)
    for i in range(states.shape[0]):
        s = states[i]
        row = indices[ptr[i]:ptr[i + 1]]
        diag[i] = ptr[i] + np.searchsorted(row, i)
        for e in range(indptr[s * n_actions], indptr[(s + 1) * n_actions]):
            j = local[succ[e]]
            if j >= 0:
                slot[e] = ptr[i] + np.searchsorted(row, j)
    return slot, diag


@njit(cache=True)
def fill_system(indptr, succ, prob, reward, g, values, policy, k, states, slot, diag, data, rhs):  # type: ignore[no-untyped-def]
    """Column ``k``'s system on the pattern: ``data`` (zeros on entry) and ``rhs`` [n] filled; the
    diagonal is 1 - g p(self) = (1 - g) + g * (probability of the other outcomes), without the
    cancellation. Returns the probability, summed over states, of outcomes that leave the set."""
    n_actions = reward.shape[1]
    exit_mass = 0.0
    for i in range(states.shape[0]):
        s = states[i]
        a = policy[s, k]
        row = s * n_actions + a
        acc = reward[s, a, k]
        leave = 0.0
        for e in range(indptr[row], indptr[row + 1]):
            t = succ[e]
            if t == s:
                continue
            leave += prob[e]
            if slot[e] >= 0:
                data[slot[e]] -= g * prob[e]
            else:
                acc += g * prob[e] * values[t, k]
                exit_mass += prob[e]
        rhs[i] = acc
        data[diag[i]] = (1.0 - g) + g * leave
    return exit_mass
