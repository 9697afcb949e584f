"""Compiled kernels of :mod:`mazeplan.solve._engine.factored`: one sparsity pattern for every policy's system.

The system (I - gamma P_pi) v = r_pi on a state set, in the local numbering ``local[s]`` (-1 off
the set), has in row i the diagonal and the outcomes of the chosen action that stay in the set;
the union over actions of those outcomes, with the diagonal, holds every policy's rows.
"""

from __future__ import annotations

import numpy as np

from mazeplan.jitcache import njit


@njit(cache=True, nogil=True)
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


@njit(cache=True, nogil=True)
def scatter(ptr, idx, vals, pattern_ptr, pattern_idx, data):  # type: ignore[no-untyped-def]
    """Add the CSR entries (``ptr``, ``idx``, ``vals``: a policy's rows, duplicates allowed) into
    ``data`` on the pattern (``pattern_ptr``, sorted ``pattern_idx``) that holds them."""
    for i in range(ptr.shape[0] - 1):
        lo = pattern_ptr[i]
        row = pattern_idx[lo:pattern_ptr[i + 1]]
        for e in range(ptr[i], ptr[i + 1]):
            data[lo + np.searchsorted(row, idx[e])] += vals[e]
