"""Load and save a maze by file name, choosing the format from the suffix."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from mazeplan.errors import FormatError, MazeplanError
from mazeplan.formats import json as json_format
from mazeplan.formats import movingai, ros, text
from mazeplan.formats._io import read_text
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
            if not 0 <= scen_index < len(problems):
                raise MazeplanError(f"{scen}: scenario index {scen_index} out of range 0..{len(problems) - 1}")
            prob = problems[scen_index]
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


def _with_file(path: Path, make: Callable[[], Maze]) -> Maze:
    """``make()``, with the file named in any error (a start or goal given for it may not fit it)."""
    try:
        return make()
    except FormatError:
        raise
    except MazeplanError as err:
        raise MazeplanError(f"{path}: {err}") from None


def save_maze(maze: Maze, path: str | Path) -> None:
    """Save a maze as JSON (``.json``), a ROS map (``.yaml``, with its image) or mazeplan text (anything else)."""
    p = Path(path)
    if p.suffix in ros.SUFFIXES:
        ros.write_ros_map(maze, p)
    else:
        p.write_text(json_format.format_json(maze) if p.suffix == ".json" else text.format_text(maze))
