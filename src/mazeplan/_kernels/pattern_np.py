"""Numpy twins of :mod:`mazeplan._kernels.pattern` (same arguments, same results; no numba)."""

from __future__ import annotations

import numpy as np

from mazeplan._kernels.upstream_np import gather


def union_pattern(indptr, succ, states, local, n_actions):  # type: ignore[no-untyped-def]
    """Twin of :func:`mazeplan._kernels.pattern.union_pattern` (the same entries in the same order)."""
    m = states.shape[0]
    count = indptr[(states + 1) * n_actions].astype(np.int64) - indptr[states * n_actions]
    cols = local[gather(indptr[::n_actions], succ, states)].astype(np.int64)
    rows = np.repeat(np.arange(m), count)
    keep = cols >= 0
    # each row: the diagonal, then the outcomes that stay in the set, in outcome order
    all_rows = np.concatenate((np.arange(m), rows[keep]))
    all_cols = np.concatenate((np.arange(m), cols[keep]))
    pos = np.argsort(all_rows, kind="stable")
    return all_rows[pos].astype(np.int32), all_cols[pos].astype(np.int32)


def scatter(ptr, idx, vals, pattern_ptr, pattern_idx, data):  # type: ignore[no-untyped-def]
    """Twin of :func:`mazeplan._kernels.pattern.scatter` (one search over row-major keys)."""
    n = ptr.shape[0] - 1
    width = int(max(pattern_idx.max(initial=0), idx.max(initial=0))) + 1
    keys = np.repeat(np.arange(n, dtype=np.int64), np.diff(pattern_ptr[:n + 1])) * width + pattern_idx
    wanted = np.repeat(np.arange(n, dtype=np.int64), np.diff(ptr)) * width + idx
    np.add.at(data, np.searchsorted(keys, wanted), vals)
