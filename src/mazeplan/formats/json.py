"""Mazes as JSON: ``{"rows": [...text rows...], "terrain": [...custom...], "start": [r, c], "goal": [r, c]}``."""

from __future__ import annotations

import json
from typing import Any

import numpy as np

from mazeplan.errors import FormatError, MazeplanError
from mazeplan.maze import Maze
from mazeplan.terrain import Legend, Terrain


def parse_json(text: str, source: str = "<string>") -> Maze:
    """Parse a maze from JSON; rows use the text format's symbols (``S``/``G`` optional when
    ``start``/``goal`` are given)."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError as err:
        raise FormatError(f"invalid JSON: {err.msg}", source, err.lineno) from None
    if not isinstance(data, dict) or not isinstance(data.get("rows"), list):
        raise FormatError("expected an object with a list 'rows'", source)
    try:
        custom = [Terrain(**t) for t in data.get("terrain", [])]
        legend = Legend.default().extended(custom)
    except (TypeError, MazeplanError) as err:
        raise FormatError(f"bad 'terrain' entry: {err}", source) from None
    rows = data["rows"]
    if not rows or not all(isinstance(r, str) for r in rows):
        raise FormatError("'rows' must be a non-empty list of strings", source)
    width = len(rows[0])
    grid = np.zeros((len(rows), width), dtype=np.int16)
    found: dict[str, Any] = {}
    for r, row in enumerate(rows):
        if len(row) != width:
            raise FormatError(f"rows[{r}] has {len(row)} cells, expected {width}", source)
        for c, ch in enumerate(row):
            if ch in "SG":
                found[ch] = (r, c)
                grid[r, c] = legend.code("free")
                continue
            code = legend.code_of_symbol(ch)
            if code is None:
                raise FormatError(f"rows[{r}] has unknown cell {ch!r} at column {c}", source)
            grid[r, c] = code
    start, goal = data.get("start", found.get("S")), data.get("goal", found.get("G"))
    if start is None or goal is None:
        raise FormatError("the maze needs a start and a goal ('S'/'G' in rows, or 'start'/'goal')", source)
    try:
        return Maze(grid, tuple(start), tuple(goal), legend, name=data.get("name", source))
    except (TypeError, MazeplanError) as err:
        raise FormatError(str(err), source) from None


def format_json(maze: Maze) -> str:
    """Write a maze as JSON."""
    default = Legend.default()
    symbols = np.array([t.symbol for t in maze.legend.terrains])
    data = {
        "name": maze.name,
        "rows": ["".join(row) for row in symbols[maze.terrain]],
        "terrain": [t.__dict__ for t in maze.legend.terrains if t not in default.terrains],
        "start": list(maze.start),
        "goal": list(maze.goal),
    }
    return json.dumps(data, indent=1) + "\n"
