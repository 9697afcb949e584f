"""Grid distances on a maze: 4-connected breadth-first move counts (compiled: the ordinal tuner
computes six of them per maze before its first proposal)."""

from __future__ import annotations

import numpy as np

from mazeplan.errors import MazeplanError
from mazeplan.jitcache import njit
from mazeplan.maze import Cell, Maze


@njit(cache=True)
def _bfs(ok: np.ndarray, r0: int, c0: int) -> np.ndarray:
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


def bfs_distances(maze: Maze, source: Cell, allowed: np.ndarray | None = None) -> np.ndarray:
    """4-connected move counts from ``source`` to every cell (-1 where unreachable).  # [H, W]

    ``allowed`` [H, W] bool restricts the cells that may be entered (default: the passable ones).

    Example:
        >>> from mazeplan import parse_text
        >>> bfs_distances(parse_text("S.#\\n..G"), (0, 0)).tolist()
        [[0, 1, -1], [1, 2, 3]]
    """
    ok = maze.passable if allowed is None else allowed & maze.passable
    return _bfs(np.ascontiguousarray(ok, dtype=np.bool_), int(source[0]), int(source[1]))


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
