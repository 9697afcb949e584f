"""Terrain changes for replanning, as a text file: a sequence of batches of changed cells, each a plain
``{cell: terrain name}`` for :func:`mazeplan.replanning.replan`.

The format (``mazeplan solve --changes FILE`` replays one replan per batch)::

    # a robot finds an obstacle, then the oil is cleaned up
    12,40 wall
    13,40 wall
    ---
    7,3 free

Each line is ``ROW,COL TERRAIN`` (a cell, 0-based as everywhere in mazeplan, and the name of a
terrain of the maze's legend, such as ``wall``, ``free``, ``oil``, ``speed_bump``, or one a ``%terrain``
line declares: letters, digits and ``_``); a line ``---``
ends a batch; ``#`` starts a comment; blank lines are ignored. A cell given twice in one batch is an
error (which one would hold?). Given the maze, every line is also checked against it before anything
is solved: the cell on the grid and neither the start nor the goal (replanning keeps both), the
terrain one of its legend's.
"""

from __future__ import annotations

import re
from pathlib import Path

from mazeplan.errors import MazeplanError
from mazeplan.files import STDIN_NAME, read_text, split_lines
from mazeplan.maze import Cell, Maze

#: One change: ``ROW,COL TERRAIN`` (the name as a terrain's: letters, digits and ``_``, checked apart).
CHANGE_LINE = re.compile(r"^([0-9]+)\s*,\s*([0-9]+)\s+(\S+)$")


def parse_changes(text: str, source: str = "<changes>", maze: Maze | None = None) -> list[dict[Cell, str]]:
    """The batches of ``text`` (see the module's format), in order, checked against ``maze`` if given; a clear
    error naming the line of a bad one.

    Example:
        >>> parse_changes("1,2 wall\\n1,3 wall\\n---\\n1,2 free\\n")
        [{(1, 2): 'wall', (1, 3): 'wall'}, {(1, 2): 'free'}]
    """
    batches: list[dict[Cell, str]] = []
    batch: dict[Cell, str] = {}
    for number, raw in enumerate(split_lines(text), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        if line == "---":
            if not batch:
                raise MazeplanError(f"{source}, line {number}: '---' ends an empty batch of changes")
            batches.append(batch)
            batch = {}
            continue
        match = CHANGE_LINE.match(line)
        if match is None or not match[3].replace("_", "").isalnum():
            raise MazeplanError(f"{source}, line {number}: expected 'ROW,COL TERRAIN' (e.g. '12,40 wall') or '---', "
                                f"got {line!r}")
        cell = (int(match[1]), int(match[2]))
        if cell in batch:
            raise MazeplanError(f"{source}, line {number}: cell {cell} is changed twice in one batch")
        if maze is not None:
            _check(maze, cell, match[3], f"{source}, line {number}")
        batch[cell] = match[3]
    if batch:
        batches.append(batch)
    if not batches:
        raise MazeplanError(f"{source}: no changes (expected lines 'ROW,COL TERRAIN')")
    return batches


def _check(maze: Maze, cell: Cell, name: str, where: str) -> None:
    h, w = maze.shape
    if not (0 <= cell[0] < h and 0 <= cell[1] < w):
        raise MazeplanError(f"{where}: cell {cell} is outside the {h} x {w} grid")
    if cell in (maze.start, maze.goal):
        raise MazeplanError(f"{where}: cell {cell} is the {'start' if cell == maze.start else 'goal'}; "
                            "replanning keeps the start and the goal")
    try:
        maze.legend.code(name)
    except MazeplanError as err:
        raise MazeplanError(f"{where}: {err}") from None


def load_changes(path: str | Path, maze: Maze | None = None) -> list[dict[Cell, str]]:
    """The batches of changes in the file at ``path`` (``-``: standard input), checked against ``maze`` if given
    (:func:`parse_changes`)."""
    return parse_changes(read_text(path), STDIN_NAME if str(path) == "-" else str(path), maze)
