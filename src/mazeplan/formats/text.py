"""mazeplan's own text format.

One character per cell: ``#`` wall, ``.`` free, ``b`` speed bump, ``o`` oil, ``S`` start and
``G`` goal (both on free terrain). Optional header lines before the grid declare custom terrain::

    %terrain mud m passable=true penalty=-3 slip=0.1

Every grid row has the same width. Reading then writing gives the same text.
"""

from __future__ import annotations

import re

import numpy as np

from mazeplan.errors import FormatError, MazeplanError
from mazeplan.files import MAX_TERRAIN, split_lines, without_bom
from mazeplan.maze import Cell, Maze
from mazeplan.terrain import Legend, Terrain

_NEWLINE_KEPT = re.compile(r"(\r\n|\r|\n)")
_TRUE = {"true": True, "yes": True, "1": True, "false": False, "no": False, "0": False}


def _parse_terrain(line: str, source: str, lineno: int) -> Terrain:
    parts = line.split()
    if len(parts) < 3:
        raise FormatError("expected '%terrain NAME SYMBOL [passable=true] [penalty=R] [slip=P]'", source, lineno)
    options: dict[str, object] = {}
    for item in parts[3:]:
        key, sep, value = item.partition("=")
        if not sep or key not in ("passable", "penalty", "slip"):
            raise FormatError(f"unknown terrain option {item!r}; expected passable=, penalty= or slip=", source, lineno)
        if key in options:
            raise FormatError(f"{key}= is given twice; give it once", source, lineno)
        try:
            options[key] = _TRUE[value.lower()] if key == "passable" else float(value)
        except (KeyError, ValueError):
            raise FormatError(f"bad value for {key}: {value!r}", source, lineno) from None
    try:
        return Terrain(parts[1], parts[2], **options)  # type: ignore[arg-type]
    except MazeplanError as err:
        raise FormatError(str(err), source, lineno) from None


def parse_text(text: str, source: str = "<string>", name: str | None = None) -> Maze:
    """Parse a maze in mazeplan's text format.

    Example:
        >>> parse_text("S.#\\n..G").shape
        (2, 3)
    """
    lines = split_lines(without_bom(text))
    legend = Legend.default()
    declared: dict[str, int] = {}
    first = 0
    while first < len(lines) and lines[first].startswith("%"):
        if not lines[first].startswith("%terrain "):
            raise FormatError("header lines must start with '%terrain '", source, first + 1)
        if first >= MAX_TERRAIN:
            raise FormatError(f"more than {MAX_TERRAIN} terrain declarations", source, first + 1)
        terrain = _parse_terrain(lines[first], source, first + 1)
        if terrain.name in declared:
            raise FormatError(f"terrain name {terrain.name!r} is declared twice "
                              f"(first on line {declared[terrain.name]})", source, first + 1)
        declared[terrain.name] = first + 1
        try:
            legend = legend.extended([terrain])
        except MazeplanError as err:
            raise FormatError(str(err), source, first + 1) from None
        first += 1
    while first < len(lines) and not lines[first].strip():  # blank lines before the grid, as after it
        first += 1
    rows = lines[first:]
    while rows and not rows[-1].strip():
        rows.pop()
    if not rows:
        raise FormatError("no grid rows", source)
    width = len(rows[0])
    grid, start, goal = _grid(rows, width, legend, source, first)
    if start is None or goal is None:
        raise FormatError(f"the maze has no {'start S' if start is None else 'goal G'}", source)
    try:
        return Maze(grid, start, goal, legend, name=name or source)
    except MazeplanError as err:  # e.g. 'free' redeclared impassable under S or G
        raise FormatError(str(err), source) from None


def _grid(rows: list[str], width: int, legend: Legend, source: str, first: int) -> tuple[np.ndarray, Cell | None,
                                                                                     Cell | None]:
    """The terrain codes of ``rows`` (all ``width`` wide) and the S and G cells, in numpy: a character a cell
    looked up in a table of code points. The first problem (a row of another width, an unknown character,
    a second S or G) is reported by :func:`_check_rows` from the row it is on, as a reader meets it."""
    lengths = np.fromiter(map(len, rows), dtype=np.int64, count=len(rows))
    wrong = np.flatnonzero(lengths != width)
    good = int(wrong[0]) if wrong.size else len(rows)
    block = "".join(rows[:good])
    points = np.frombuffer(block.encode("latin-1"), dtype=np.uint8) if block.isascii() else \
        np.frombuffer(block.encode("utf-32-le"), dtype=np.uint32)
    table = np.full(256 if points.dtype == np.uint8 else 0x110000, -1, dtype=np.int16)
    for code, t in enumerate(legend.terrains):
        if ord(t.symbol) < table.size:
            table[ord(t.symbol)] = code
    table[[ord("S"), ord("G")]] = legend.code("free")
    grid = table[points].reshape(good, width)
    ends = [np.flatnonzero(points == ord(ch))[:2] for ch in "SG"]
    problems = [np.flatnonzero(grid.ravel() < 0)[:1], *(e[1:] for e in ends)]
    bad = min([good, *(int(p[0]) // max(width, 1) for p in problems if p.size)])
    start, goal = (divmod(int(e[0]), width) if e.size and e[0] < bad * width else None for e in ends)
    if bad < len(rows):
        _check_rows(rows[bad:], width, legend, source, first + bad, start, goal)
    return grid, start, goal


def _check_rows(rows: list[str], width: int, legend: Legend, source: str, first: int, start: Cell | None,
                goal: Cell | None) -> None:
    """Raise the first problem of ``rows`` (line ``first + 1`` on), given the S and G found above them."""
    for r, row in enumerate(rows):
        lineno = first + r + 1
        if len(row) != width:
            raise FormatError(f"row has {len(row)} cells, expected {width} like the first row", source, lineno)
        for c, ch in enumerate(row):
            if ch in "SG":
                if (start if ch == "S" else goal) is not None:
                    raise FormatError(f"a second {'start' if ch == 'S' else 'goal'} {ch!r} at column {c}", source,
                                      lineno)
                start, goal = ((first + r, c), goal) if ch == "S" else (start, (first + r, c))
            elif legend.code_of_symbol(ch) is None:
                known = ", ".join(f"{t.symbol!r} {t.name}" for t in legend.terrains)
                raise FormatError(f"unknown cell {ch!r} at column {c}; expected one of {known}, 'S' or 'G'",
                                  source, lineno)


def implied_shape(head: str, size: int) -> tuple[int, int] | None:
    """(rows, cols) of the maze whose file of ``size`` bytes begins with ``head``: the first grid row's width,
    and as many rows as lines of that width fit in the file after it; None if ``head`` holds no whole grid row.

    Example:
        >>> implied_shape("%terrain mud m\\nS.......\\n", 10_000)
        (1109, 8)
    """
    lines = _NEWLINE_KEPT.split(head)
    offset, k = 0, 0
    while k + 1 < len(lines) and (lines[k].startswith("%") or not lines[k].strip()):
        offset += len(lines[k].encode()) + len(lines[k + 1].encode())
        k += 2
    if k + 1 >= len(lines):
        return None
    row = len(lines[k].encode()) + len(lines[k + 1].encode())
    return (size - offset) // row, len(lines[k])


def _number(x: float) -> str:
    """Shortest text that reads back as exactly ``x`` (``-3``, ``0.1``, ``-3.1234567``)."""
    short = f"{x:g}"
    return short if float(short) == x else repr(float(x))


def _format_terrain(t: Terrain) -> str:
    return (f"%terrain {t.name} {t.symbol} passable={'true' if t.passable else 'false'} "
            f"penalty={_number(t.penalty)} slip={_number(t.slip)}")


def format_text(maze: Maze, path: list[tuple[int, int]] | None = None, header: bool = True) -> str:
    """Write a maze in mazeplan's text format (``path`` cells drawn as ``*`` for display only;
    ``header=False`` leaves out the ``%terrain`` lines, for display).

    Example:
        >>> format_text(parse_text("S.#\\n..G"))
        'S.#\\n..G\\n'
    """
    default = Legend.default()
    lines = [_format_terrain(t) for t in maze.legend.terrains if t not in default.terrains] if header else []
    points = np.array([ord(t.symbol) for t in maze.legend.terrains], dtype=np.uint32)
    chars = np.full((maze.shape[0], maze.shape[1] + 1), ord("\n"), dtype=np.uint32)
    chars[:, :-1] = points[maze.terrain]
    for cell in path or []:
        chars[cell] = ord("*")
    chars[maze.start] = ord("S")
    chars[maze.goal] = ord("G")
    return "".join(line + "\n" for line in lines) + chars.tobytes().decode("utf-32-le")
