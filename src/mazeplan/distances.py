"""Grid distances on a maze: 4-connected breadth-first move counts."""

from __future__ import annotations

from collections import deque

import numpy as np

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
    h, w = ok.shape
    dist = np.full((h, w), -1, dtype=np.int64)
    dist[source] = 0
    queue = deque([source])
    while queue:
        r, c = queue.popleft()
        for nr, nc in ((r - 1, c), (r + 1, c), (r, c - 1), (r, c + 1)):
            if 0 <= nr < h and 0 <= nc < w and ok[nr, nc] and dist[nr, nc] < 0:
                dist[nr, nc] = dist[r, c] + 1
                queue.append((nr, nc))
    return dist


def shortest_steps(maze: Maze) -> int:
    """Fewest 4-connected moves from start to goal, ignoring terrain costs; a clear error if none.

    Example:
        >>> from mazeplan import parse_text
        >>> shortest_steps(parse_text("S.b\\n#.G"))
        3
    """
    d = int(bfs_distances(maze, maze.start)[maze.goal])
    if d < 0:
        raise MazeplanError(f"maze {maze.name!r}: the goal {maze.goal} cannot be reached from the start {maze.start}")
    return d
