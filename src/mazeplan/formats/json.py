"""Mazes as JSON: ``{"rows": [...text rows...], "terrain": [...custom...], "start": [r, c], "goal": [r, c]}``."""

from __future__ import annotations

import json
from typing import Any

import numpy as np

from mazeplan.errors import FormatError, MazeplanError
from mazeplan.files import MAX_TERRAIN
from mazeplan.maze import Maze
from mazeplan.terrain import Legend, Terrain

_TERRAIN_FIELDS = {"name": str, "symbol": str, "passable": bool, "penalty": float, "slip": float}


def terrain_entry(entry: Any, k: int, source: str) -> Terrain:
    """Terrain ``k`` of a file's ``terrain`` list (an object of Terrain fields), or a FormatError naming ``source``."""
    if not isinstance(entry, dict):
        raise FormatError(f"bad 'terrain' entry {k}: expected an object, got {type(entry).__name__}", source)
    unknown = sorted(set(entry) - set(_TERRAIN_FIELDS))
    if unknown:
        raise FormatError(f"bad 'terrain' entry {k}: unknown field {unknown[0]!r}; expected "
                          f"{', '.join(_TERRAIN_FIELDS)}", source)
    for key, kind in _TERRAIN_FIELDS.items():
        value = entry.get(key)
        ok = (isinstance(value, (int, float)) and not isinstance(value, bool)) if kind is float \
            else isinstance(value, kind)
        if key in entry and not ok:
            raise FormatError(f"bad 'terrain' entry {k}: {key!r} must be a {kind.__name__}, got {value!r}", source)
    if "name" not in entry or "symbol" not in entry:
        raise FormatError(f"bad 'terrain' entry {k}: needs 'name' and 'symbol'", source)
    try:
        return Terrain(**entry)
    except MazeplanError as err:
        raise FormatError(f"bad 'terrain' entry: {err}", source) from None


def _cell(value: Any, what: str, source: str) -> tuple[int, int]:
    if not (isinstance(value, list) and len(value) == 2
            and all(isinstance(x, int) and not isinstance(x, bool) for x in value)):
        raise FormatError(f"{what!r} must be [row, col] (two integers), got {json.dumps(value)[:40]}", source)
    return (value[0], value[1])


def parse_json(text: str, source: str = "<string>") -> Maze:
    """Parse a maze from JSON; rows use the text format's symbols (``S``/``G`` optional when
    ``start``/``goal`` are given)."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError as err:
        raise FormatError(f"invalid JSON: {err.msg}", source, err.lineno) from None
    except ValueError as err:  # e.g. an integer with more digits than Python converts
        raise FormatError(f"invalid JSON: {err}", source) from None
    except RecursionError:
        raise FormatError("invalid JSON: nested too deeply", source) from None
    if not isinstance(data, dict) or not isinstance(data.get("rows"), list):
        raise FormatError("expected an object with a list 'rows'", source)
    unknown = sorted(set(data) - {"name", "rows", "terrain", "start", "goal"})
    if unknown:
        raise FormatError(f"unknown field {unknown[0]!r}; expected name, rows, terrain, start, goal", source)
    entries = data.get("terrain", [])
    if not isinstance(entries, list):
        raise FormatError("'terrain' must be a list of objects", source)
    if len(entries) > MAX_TERRAIN:
        raise FormatError(f"more than {MAX_TERRAIN} terrain declarations", source)
    custom = [terrain_entry(t, k, source) for k, t in enumerate(entries)]
    try:
        legend = Legend.default().extended(custom)
    except MazeplanError as err:
        raise FormatError(f"bad 'terrain' entry: {err}", source) from None
    name = data.get("name", source)
    if not isinstance(name, str):
        raise FormatError(f"'name' must be a string, got {json.dumps(name)[:40]}", source)
    rows = data["rows"]
    if not rows or not all(isinstance(r, str) for r in rows):
        raise FormatError("'rows' must be a non-empty list of strings", source)
    width = len(rows[0])
    if width == 0:
        raise FormatError("rows[0] is empty", source)
    grid = np.zeros((len(rows), width), dtype=np.int16)
    found: dict[str, Any] = {}
    for r, row in enumerate(rows):
        if len(row) != width:
            raise FormatError(f"rows[{r}] has {len(row)} cells, expected {width}", source)
        for c, ch in enumerate(row):
            if ch in "SG":
                if ch in found:
                    raise FormatError(f"rows[{r}] has a second {'start' if ch == 'S' else 'goal'} {ch!r} at "
                                      f"column {c}", source)
                found[ch] = (r, c)
                grid[r, c] = legend.code("free")
                continue
            code = legend.code_of_symbol(ch)
            if code is None:
                raise FormatError(f"rows[{r}] has unknown cell {ch!r} at column {c}", source)
            grid[r, c] = code
    start = _cell(data["start"], "start", source) if "start" in data else found.get("S")
    goal = _cell(data["goal"], "goal", source) if "goal" in data else found.get("G")
    for key, ch, cell in (("start", "S", start), ("goal", "G", goal)):
        if ch in found and found[ch] != cell:
            raise FormatError(f"{key!r} {cell} and {ch!r} in rows at {found[ch]} disagree", source)
    if start is None or goal is None:
        raise FormatError("the maze needs a start and a goal ('S'/'G' in rows, or 'start'/'goal')", source)
    try:
        return Maze(grid, start, goal, legend, name=name)
    except MazeplanError as err:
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
