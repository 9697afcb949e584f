"""Grid distances on a maze: 4-connected breadth-first move counts (the ordinal tuner makes five of
them per maze before its first proposal), by :mod:`mazeplan._kernels.bfs` (compiled) or its numpy twin
:mod:`mazeplan._kernels.bfs_np` on small mazes (:func:`mazeplan._kernels.pick`)."""

from __future__ import annotations

import numpy as np

from mazeplan._kernels import pick
from mazeplan.errors import MazeplanError
from mazeplan.maze import Cell, Maze


def bfs_distances(maze: Maze, source: Cell, allowed: np.ndarray | None = None) -> np.ndarray:
    """4-connected move counts from ``source`` to every cell (-1 where unreachable).  # [H, W]

    ``allowed`` [H, W] bool restricts the cells that may be entered (default: the passable ones).

    Example:
        >>> from mazeplan import parse_text
        >>> bfs_distances(parse_text("S.#\\n..G"), (0, 0)).tolist()
        [[0, 1, -1], [1, 2, 3]]
    """
    ok = maze.passable if allowed is None else allowed & maze.passable
    bfs = pick("bfs", ok.size).bfs
    return bfs(np.ascontiguousarray(ok, dtype=np.bool_), int(source[0]), int(source[1]))


def shortest_steps(maze: Maze, from_start: np.ndarray | None = None) -> int:
    """Fewest 4-connected moves from start to goal, ignoring terrain costs; a clear error if none.

    ``from_start`` [H, W] is :func:`bfs_distances` from the start where the caller holds it already (no search then).

    Example:
        >>> from mazeplan import parse_text
        >>> shortest_steps(parse_text("S.b\\n#.G"))
        3
    """
    d = int((bfs_distances(maze, maze.start) if from_start is None else from_start)[maze.goal])
    if d < 0:
        raise MazeplanError(f"maze {maze.name!r}: the goal {maze.goal} cannot be reached from the start {maze.start}")
    return d
