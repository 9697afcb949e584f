"""Moving AI Lab benchmark maps (.map) and scenarios (.scen), after Sturtevant (2012).

Passable: ``.`` and ``G`` (ground), ``S`` (swamp). Impassable: ``@`` and ``O`` (out of
bounds), ``T`` (trees) and ``W`` (water, which ground cannot step into). Moves are
8-connected with diagonal length sqrt 2 and no corner cutting.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mazeplan.errors import FormatError
from mazeplan.files import read_text, split_lines
from mazeplan.maze import Cell, Maze
from mazeplan.terrain import WALL, Legend, Terrain

SWAMP = Terrain("swamp", "~")
TREE = Terrain("tree", "T", passable=False)
WATER = Terrain("water", "w", passable=False)
#: The legend of a Moving AI map: the built-ins plus swamp, tree and water.
MOVINGAI_LEGEND = Legend.default().extended([SWAMP, TREE, WATER])
_CODES = {".": "free", "G": "free", "S": "swamp", "@": "wall", "O": "wall", "T": "tree", "W": "water"}


def parse_map(text: str, source: str = "<string>") -> np.ndarray:
    """Parse a .map file into a terrain grid (codes of :data:`MOVINGAI_LEGEND`).  # [H, W]"""
    lines = split_lines(text)
    header: dict[str, str] = {}
    i = 0
    while i < len(lines) and lines[i].strip() != "map":
        key, _, value = lines[i].strip().partition(" ")
        if key not in ("type", "height", "width"):
            raise FormatError(f"expected 'type', 'height', 'width' or 'map', got {lines[i][:40]!r}", source, i + 1)
        header[key] = value.strip()
        i += 1
    if i == len(lines):
        raise FormatError("no 'map' line before the grid", source)
    try:
        height, width = int(header["height"]), int(header["width"])
    except (KeyError, ValueError):
        raise FormatError("header needs integer 'height' and 'width'", source) from None
    if height <= 0 or width <= 0:
        raise FormatError(f"height and width must be positive, got {height} x {width}", source)
    rows = lines[i + 1:i + 1 + height]
    if len(rows) < height:
        raise FormatError(f"expected {height} grid rows, found {len(rows)}", source, i + 1 + len(rows))
    code = {ch: MOVINGAI_LEGEND.code(name) for ch, name in _CODES.items()}
    for r, row in enumerate(rows):  # check every row before allocating the grid the header asks for
        lineno = i + 2 + r
        if len(row) != width:
            raise FormatError(f"row has {len(row)} cells, expected {width}", source, lineno)
        if not set(row) <= code.keys():
            bad = next(c for c, ch in enumerate(row) if ch not in code)
            raise FormatError(f"unknown map character {row[bad]!r} at column {bad}; expected one of . G S @ O T W",
                              source, lineno)
    extra = next((k for k in range(i + 1 + height, len(lines)) if lines[k].strip()), None)
    if extra is not None:
        raise FormatError(f"unexpected text after the {height} grid rows the header declares", source, extra + 1)
    table = np.zeros(128, dtype=np.int8)  # every character is one of the codes' (ASCII) by now
    for symbol, terrain_code in code.items():
        table[ord(symbol)] = terrain_code
    grid = np.empty((height, width), dtype=np.int8)
    for r, row in enumerate(rows):
        grid[r] = table[np.frombuffer(row.encode("ascii"), dtype=np.uint8)]
    return grid


@dataclass(frozen=True)
class MovingAIScenario:
    """One problem line of a .scen file. Cells are (row, col), i.e. (y, x) of the file."""

    bucket: int
    map_name: str
    width: int
    height: int
    start: Cell
    goal: Cell
    optimal_length: float


def parse_scen(text: str, source: str = "<string>") -> list[MovingAIScenario]:
    """Parse a .scen file (version 1 or 1.0, tab- or space-separated)."""
    lines = split_lines(text)
    if not lines or not lines[0].startswith("version"):
        raise FormatError("expected a first line 'version 1'", source, 1)
    out = []
    for n, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        f = line.split("\t") if "\t" in line else line.split()
        if len(f) != 9:
            raise FormatError(f"expected 9 fields (bucket map w h sx sy gx gy length), got {len(f)}", source, n)
        try:
            bucket, w, h, sx, sy, gx, gy = (int(f[k]) for k in (0, 2, 3, 4, 5, 6, 7))
            length = float(f[8])
        except ValueError:
            raise FormatError("bucket, sizes and coordinates must be integers, the length a number",
                              source, n) from None
        if w <= 0 or h <= 0:
            raise FormatError(f"map width and height must be positive, got {w} x {h}", source, n)
        if not (0 <= sx < w and 0 <= sy < h and 0 <= gx < w and 0 <= gy < h):
            raise FormatError(f"start ({sx}, {sy}) or goal ({gx}, {gy}) (x, y) is outside the {w} x {h} map",
                              source, n)
        if not (math.isfinite(length) and length >= 0):
            raise FormatError(f"the optimal length must be a finite number >= 0, got {f[8]!r}", source, n)
        out.append(MovingAIScenario(bucket, f[1], w, h, (sy, sx), (gy, gx), length))
    return out


def read_scen(path: str | Path) -> list[MovingAIScenario]:
    """Read a .scen file."""
    p = Path(path)
    return parse_scen(read_text(p), str(p))


def maze_from_map(grid: np.ndarray, start: Cell, goal: Cell, name: str) -> Maze:
    """A Maze over a Moving AI terrain grid."""
    return Maze(grid, start, goal, MOVINGAI_LEGEND, name=name)


#: The character written for each terrain a .map can hold.
_SYMBOLS = {"free": ".", "wall": "@", "swamp": "S", "tree": "T", "water": "W"}


def format_map(maze: Maze) -> str:
    """A maze as a Moving AI .map (``type octile``); a .map keeps no start or goal, nor other terrain.

    Example:
        >>> from mazeplan.formats.text import parse_text
        >>> print(format_map(parse_text("S.#\\n..G")), end="")
        type octile
        height 2
        width 3
        map
        ..@
        ...
    """
    names = maze.legend.names
    present = np.unique(maze.terrain)
    other = [names[c] for c in present if names[c] not in _SYMBOLS]
    if other:
        raise FormatError(f"a Moving AI .map holds only {', '.join(_SYMBOLS)}; this maze has {', '.join(other)} "
                          "(write .txt or .json to keep it)", maze.name)
    symbols = np.array([_SYMBOLS.get(n, "?") for n in names])
    rows = ["".join(row) for row in symbols[maze.terrain]]
    return f"type octile\nheight {maze.shape[0]}\nwidth {maze.shape[1]}\nmap\n" + "".join(r + "\n" for r in rows)


__all__ = ["MOVINGAI_LEGEND", "MovingAIScenario", "format_map", "maze_from_map", "parse_map", "parse_scen",
           "read_scen", "WALL"]
