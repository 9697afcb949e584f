"""Compiled breadth-first search on a grid (numba, cached on disk); :mod:`mazeplan._kernels.bfs_np` is its twin."""

from __future__ import annotations

import numpy as np

from mazeplan.jitcache import njit


@njit(cache=True)
def bfs(ok: np.ndarray, r0: int, c0: int) -> np.ndarray:
    """[H, W] 4-connected move counts from (r0, c0) through the ``ok`` cells (-1 where unreachable)."""
    h, w = ok.shape
    dist = np.full((h, w), -1, dtype=np.int64)
    queue = np.empty(h * w, dtype=np.int64)
    dist[r0, c0] = 0
    queue[0] = r0 * w + c0
    head, tail = 0, 1
    while head < tail:
        r, c = divmod(queue[head], w)
        head += 1
        d = dist[r, c] + 1
        for dr, dc in ((-1, 0), (1, 0), (0, -1), (0, 1)):
            nr, nc = r + dr, c + dc
            if 0 <= nr < h and 0 <= nc < w and ok[nr, nc] and dist[nr, nc] < 0:
                dist[nr, nc] = d
                queue[tail] = nr * w + nc
                tail += 1
    return dist
