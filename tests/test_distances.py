"""Grid distances (compiled and numpy twin) against scipy's breadth-first shortest paths on the same
4-connected graph."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import shortest_path

from mazeplan.distances import bfs_distances
from mazeplan.generate import multi_modal


def scipy_distances(ok: np.ndarray, source: tuple[int, int]) -> np.ndarray:
    h, w = ok.shape
    idx = np.arange(h * w).reshape(h, w)
    rows, cols = [], []
    for a, b in ((idx[:, :-1], idx[:, 1:]), (idx[:-1, :], idx[1:, :])):
        keep = ok.ravel()[a.ravel()] & ok.ravel()[b.ravel()]
        rows += [a.ravel()[keep], b.ravel()[keep]]
        cols += [b.ravel()[keep], a.ravel()[keep]]
    r, c = np.concatenate(rows), np.concatenate(cols)
    graph = coo_matrix((np.ones(r.size), (r, c)), shape=(h * w, h * w)).tocsr()
    d = shortest_path(graph, unweighted=True, indices=idx[source]).reshape(h, w)
    return np.where(np.isinf(d), -1, d).astype(np.int64)


@pytest.mark.parametrize("kernels", ["compiled", "numpy"])
@pytest.mark.parametrize("seed", range(6))
def test_bfs_matches_scipy(seed, kernels, monkeypatch):
    """The compiled search (:mod:`mazeplan._kernels.bfs`) and its numpy twin, against scipy."""
    monkeypatch.setenv("MAZEPLAN_KERNELS", kernels)
    maze = multi_modal(rows=17, cols=23, seed=seed, wall_fraction=0.3)
    rng = np.random.default_rng(seed)
    allowed = rng.random(maze.shape) > 0.2
    allowed[maze.start] = True
    for mask in (None, allowed):
        ok = maze.passable if mask is None else maze.passable & mask
        assert np.array_equal(bfs_distances(maze, maze.start, mask), scipy_distances(ok, maze.start))
