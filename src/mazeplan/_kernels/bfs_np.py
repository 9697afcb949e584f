"""Numpy twin of :mod:`mazeplan._kernels.bfs` (same arguments, same results; no numba): one wavefront per
move, over the flat indices of a grid padded with a blocked border."""

from __future__ import annotations

import numpy as np


def bfs(ok: np.ndarray, r0: int, c0: int) -> np.ndarray:
    """Twin of :func:`mazeplan._kernels.bfs.bfs`."""
    h, w = ok.shape
    padded = np.zeros((h + 2, w + 2), dtype=bool)
    padded[1:-1, 1:-1] = ok
    open_ = padded.ravel()
    dist = np.full(open_.size, -1, dtype=np.int64)
    steps = np.array([-(w + 2), w + 2, -1, 1])
    front = np.array([(r0 + 1) * (w + 2) + c0 + 1])
    dist[front] = 0
    d = 0
    while front.size:
        d += 1
        near = (front[:, None] + steps).ravel()
        near = np.unique(near[open_[near] & (dist[near] < 0)])
        dist[near] = d
        front = near
    return dist.reshape(h + 2, w + 2)[1:-1, 1:-1].copy()
