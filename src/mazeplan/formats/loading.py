"""Load and save a maze by file name, choosing the format from the suffix."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from mazeplan.errors import FormatError, MazeplanError
from mazeplan.files import read_stdin, read_text, write_atomic
from mazeplan.formats import json as json_format
from mazeplan.formats import movingai, ros, text
from mazeplan.maze import Cell, Maze


def load_maze(path: str | Path, *, start: Cell | None = None, goal: Cell | None = None,
              scen: str | Path | None = None, scen_index: int = 0) -> Maze:
    """Load a maze: ``.map`` (Moving AI; start and goal from ``scen`` line ``scen_index`` or
    given), ``.json``, ``.yaml`` (a ROS map), or anything else as mazeplan text.

    Example:
        >>> import tempfile, pathlib
        >>> p = pathlib.Path(tempfile.mkdtemp()) / "m.txt"; _ = p.write_text("S.G\\n")
        >>> load_maze(p).goal
        (0, 2)
    """
    if str(path) == "-":
        return _from_stdin(start, goal)
    p = Path(path)
    if scen is not None and p.suffix != ".map":
        raise MazeplanError(f"{scen}: a scenario file gives start and goal for a Moving AI .map, and {p} is not "
                            "one; give --start and --goal instead")
    if p.suffix in ros.SUFFIXES:
        return ros.load_ros_maze(p, start, goal)
    body = read_text(p)
    if p.suffix == ".map":
        grid = movingai.parse_map(body, str(p))
        if scen is not None:
            problems = movingai.read_scen(scen)
            if not problems:
                raise MazeplanError(f"{scen}: the scenario file has no problem lines")
            if not 0 <= scen_index < len(problems):
                raise MazeplanError(f"{scen}: scenario index {scen_index} out of range 0..{len(problems) - 1}")
            prob = problems[scen_index]
            if Path(prob.map_name.replace("\\", "/")).name != p.name:
                raise MazeplanError(f"{scen}: line {scen_index} is a problem on map {prob.map_name!r}, not on {p.name}")
            if (prob.height, prob.width) != grid.shape:
                raise MazeplanError(f"{scen}: scenario is for a {prob.width} x {prob.height} map, "
                                    f"{p} is {grid.shape[1]} x {grid.shape[0]}")
            start, goal = start or prob.start, goal or prob.goal
        if start is None or goal is None:
            raise MazeplanError(f"{p}: a .map file has no start or goal; give --scen FILE or --start and --goal")
        return _with_file(p, lambda: movingai.maze_from_map(grid, start, goal, p.stem))
    maze = json_format.parse_json(body, str(p)) if p.suffix == ".json" else text.parse_text(body, str(p), p.stem)
    if start is not None or goal is not None:
        maze = _with_file(p, lambda: maze.with_endpoints(start, goal))
    return maze


def _from_stdin(start: Cell | None, goal: Cell | None) -> Maze:
    """A maze read from standard input: JSON if it starts with ``{``, else mazeplan text."""
    body = read_stdin()
    if body.lstrip().startswith("type "):
        raise MazeplanError("<stdin>: a Moving AI .map has no start or goal; give it as a file with --scen")
    maze = json_format.parse_json(body, "<stdin>") if body.lstrip().startswith("{") \
        else text.parse_text(body, "<stdin>", "stdin")
    return _with_file(Path("<stdin>"), lambda: maze.with_endpoints(start, goal)) if start or goal else maze


def _with_file(path: Path, make: Callable[[], Maze]) -> Maze:
    """``make()``, with the file named in any error (a start or goal given for it may not fit it)."""
    try:
        return make()
    except FormatError:
        raise
    except MazeplanError as err:
        raise MazeplanError(f"{path}: {err}") from None


def save_maze(maze: Maze, path: str | Path) -> None:
    """Save a maze in the format its suffix names: JSON (``.json``), Moving AI (``.map``: no start, goal
    or terrain beyond its own), a ROS map (``.yaml``, with its image), else mazeplan text.

    The file is formatted first and written whole (see :func:`~mazeplan.files.write_atomic`).
    """
    p = Path(path)
    if p.suffix in ros.SUFFIXES:
        ros.write_ros_map(maze, p)
        return
    formats = {".json": json_format.format_json, ".map": movingai.format_map}
    write_atomic(p, formats.get(p.suffix, text.format_text)(maze))


def is_maze_file(path: str | Path) -> bool:
    """Whether ``path`` holds a maze in the format of its suffix (start and goal not needed).

    Example:
        >>> import tempfile, pathlib
        >>> p = pathlib.Path(tempfile.mkdtemp()) / "m.txt"; _ = p.write_text("S.G\\n")
        >>> is_maze_file(p), is_maze_file(p.with_name("none.txt"))
        (True, False)
    """
    p = Path(path)
    try:
        if p.suffix in ros.SUFFIXES:
            ros.read_ros_map(p)
        elif p.suffix == ".map":
            movingai.parse_map(read_text(p), str(p))
        else:
            load_maze(p)
    except MazeplanError:
        return False
    return True
