"""The maze features of a study's start: each of the maze's breadth-first searches made once, the start's
shared with the scenario, and the distances they share those of an independent graph search."""

from __future__ import annotations

import sys

import numpy as np
import pytest
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import shortest_path

import mazeplan.distances
from mazeplan.tune.ordinal.features import maze_features
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import default_space
from mazeplan.tune.strategies import make_strategy
from mazeplan.tune.study import create_study


def _count_searches(monkeypatch: pytest.MonkeyPatch) -> list[tuple[tuple[int, int], bytes | None]]:
    """Every breadth-first search from now on, as (source, allowed mask or None), from whichever mazeplan module
    calls :func:`mazeplan.distances.bfs_distances`."""
    original = mazeplan.distances.bfs_distances
    calls: list[tuple[tuple[int, int], bytes | None]] = []

    def counting(maze, source, allowed=None):
        calls.append((tuple(source), None if allowed is None else allowed.tobytes()))
        return original(maze, source, allowed)

    for module in list(sys.modules.values()):
        if getattr(module, "__name__", "").startswith("mazeplan") and \
                getattr(module, "bfs_distances", None) is original:
            monkeypatch.setattr(module, "bfs_distances", counting)
    return calls


def test_a_study_start_searches_each_of_the_mazes_grids_once(maze, monkeypatch):
    """The start's distances serve the default horizon, the maze features and the context features; the goal's
    and the three detours' (around bumps, around oil, around both) are the features' own: five searches, none
    made twice (seven before: the start's three times)."""
    make_strategy("ordinal")  # its modules imported before counting
    calls = _count_searches(monkeypatch)
    study = create_study(Scenario.default(maze), default_space(), make_strategy("ordinal"), seed=0)
    study.ask()
    assert len(calls) == len(set(calls)) == 5
    assert sorted(source for source, _ in calls) == sorted([maze.start] * 4 + [maze.goal])


def _graph_distances(passable: np.ndarray, source: tuple[int, int]) -> np.ndarray:
    """Move counts over the 4-connected graph of the passable cells by scipy's shortest paths (-1: unreachable)."""
    h, w = passable.shape
    index = np.arange(h * w).reshape(h, w)
    rows, cols = [], []
    for a, b in ((passable[:, :-1] & passable[:, 1:], (index[:, :-1], index[:, 1:])),
                 (passable[:-1, :] & passable[1:, :], (index[:-1, :], index[1:, :]))):
        rows.append(b[0][a])
        cols.append(b[1][a])
    r, c = np.concatenate(rows), np.concatenate(cols)
    graph = coo_matrix((np.ones(r.size), (r, c)), shape=(h * w, h * w))
    d = shortest_path(graph, directed=False, unweighted=True, indices=index[source])
    return np.where(np.isfinite(d), d, -1).reshape(h, w)


def test_the_shared_distances_are_a_graph_search_and_give_the_same_features(maze):
    scenario = Scenario.default(maze)
    assert np.array_equal(scenario.from_start, _graph_distances(maze.passable, maze.start))
    assert scenario.shortest == _graph_distances(maze.passable, maze.start)[maze.goal]
    assert np.array_equal(maze_features(maze, scenario.from_start), maze_features(maze))
