"""Path plots: the maze with one or more paths in different colours (the paper's Figures 6-8).

:func:`path_plot_data` builds the plotted data; :func:`plot_path` only draws it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from matplotlib.artist import Artist
from matplotlib.axes import Axes

from mazeplan.errors import MazeplanError
from mazeplan.maze import Cell, Maze
from mazeplan.plot import _draw
from mazeplan.plot.style import PATH_COLORS, terrain_styles
from mazeplan.rollout import GridPath
from mazeplan.terrain import Legend

PathLike = GridPath | Sequence[Cell]


def path_xy(path: PathLike) -> np.ndarray:
    """Plot coordinates of a path's cells: x = column, y = row.  # [N, 2] float64

    Example:
        >>> path_xy([(0, 0), (0, 1), (1, 1)]).tolist()
        [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]
    """
    cells = path.cells if isinstance(path, GridPath) else list(path)
    if not cells:
        return np.zeros((0, 2))
    arr = np.asarray(cells, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise MazeplanError(f"a path is a list of (row, col) cells, got an array of shape {arr.shape}")
    return arr[:, ::-1].copy()


@dataclass(frozen=True, eq=False)
class PathPlotData:
    """A maze and the paths drawn on it.

    Attributes:
        terrain: Terrain code of each cell.  # [H, W] int
        legend: The maze's terrain legend.
        start: Start cell (row, col).
        goal: Goal cell (row, col).
        lines: Plot coordinates of each path, x = column, y = row.  # each [N_i, 2] float64
        labels: Legend label of each path.
        steps: Number of moves of each path.
        name: The maze's name.
    """

    terrain: np.ndarray  # [H, W]
    legend: Legend
    start: Cell
    goal: Cell
    lines: tuple[np.ndarray, ...]  # each [N_i, 2]
    labels: tuple[str, ...]
    steps: tuple[int, ...]
    name: str = "maze"

    @property
    def shape(self) -> tuple[int, int]:
        """(rows, cols)."""
        return self.terrain.shape  # type: ignore[return-value]

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, PathPlotData):
            return NotImplemented
        return (
            np.array_equal(self.terrain, other.terrain)
            and (self.legend, self.start, self.goal, self.labels, self.steps, self.name)
            == (other.legend, other.start, other.goal, other.labels, other.steps, other.name)
            and len(self.lines) == len(other.lines)
            and all(a.shape == b.shape and np.array_equal(a, b) for a, b in zip(self.lines, other.lines))
        )


def path_plot_data(maze: Maze, paths: PathLike | Sequence[PathLike], labels: Sequence[str] | None = None
                   ) -> PathPlotData:
    """The plotted data of ``paths`` (one path or a list of them) on ``maze``.

    Args:
        maze: The maze drawn underneath.
        paths: A :class:`~mazeplan.rollout.GridPath` or a list of (row, col) cells, or a list of those.
        labels: One legend label per path; ``"path"`` or ``"path 1"``, ``"path 2"``, ... when None.

    Raises:
        MazeplanError: When the labels do not match the paths, or a path leaves the maze or
            enters impassable terrain.

    Example:
        >>> from mazeplan import parse_text
        >>> d = path_plot_data(parse_text("S.G"), [(0, 0), (0, 1), (0, 2)], labels=["direct"])
        >>> d.labels, d.steps, d.lines[0][:, 0].tolist()
        (('direct',), (2,), [0.0, 1.0, 2.0])
    """
    group = _as_list(paths)
    if labels is None:
        names = ("path",) if len(group) == 1 else tuple(f"path {i + 1}" for i in range(len(group)))
    else:
        names = tuple(str(x) for x in labels)
        if len(names) != len(group):
            raise MazeplanError(f"plot_path: {len(names)} labels for {len(group)} paths")
    lines = []
    h, w = maze.shape
    passable = maze.passable
    for label, p in zip(names, group):
        xy = path_xy(p)
        cols, rows = xy[:, 0].astype(int), xy[:, 1].astype(int)
        inside = (rows >= 0) & (rows < h) & (cols >= 0) & (cols < w)
        if not inside.all():
            bad = int(np.flatnonzero(~inside)[0])
            cell = (int(rows[bad]), int(cols[bad]))
            raise MazeplanError(f"path {label!r}: cell {cell} is outside the {h} x {w} maze")
        blocked = ~passable[rows, cols]
        if blocked.any():
            bad = int(np.flatnonzero(blocked)[0])
            raise MazeplanError(f"path {label!r}: cell {(int(rows[bad]), int(cols[bad]))} is impassable "
                                f"({maze.terrain_name((int(rows[bad]), int(cols[bad])))})")
        xy.setflags(write=False)
        lines.append(xy)
    steps = tuple(max(len(line) - 1, 0) for line in lines)
    terrain = np.array(maze.terrain)
    terrain.setflags(write=False)
    return PathPlotData(terrain, maze.legend, maze.start, maze.goal, tuple(lines), names, steps, maze.name)


def _as_list(paths: PathLike | Sequence[PathLike]) -> list[PathLike]:
    if isinstance(paths, GridPath):
        return [paths]
    items = list(paths)
    if not items:
        raise MazeplanError("plot_path: no paths given")
    first = items[0]
    if isinstance(first, tuple) and len(first) == 2 and all(isinstance(v, (int, np.integer)) for v in first):
        return [items]  # type: ignore[list-item]  # one path given as a list of cells
    return items  # type: ignore[return-value]


def plot_path(maze: Maze, paths: PathLike | Sequence[PathLike], ax: Axes | None = None,
              labels: Sequence[str] | None = None, title: str | None = None) -> Axes:
    """Draw the maze's terrain with one or more paths in different colours.

    Args:
        maze: The maze.
        paths: One path or several (see :func:`path_plot_data`), e.g. the low- and high-penalty plans' paths.
        ax: Axes to draw on; a new headless figure when None.
        labels: One legend label per path.
        title: Axes title; the maze's name when None, none when ``""``.

    Returns:
        The axes drawn on.

    Example:
        >>> from mazeplan import RewardPolicy, parse_text
        >>> from mazeplan.planning import plan
        >>> m = parse_text("S.b.\\n....\\n...G")
        >>> low, high = plan(m, RewardPolicy.low_penalty()), plan(m, RewardPolicy.high_penalty())
        >>> ax = plot_path(m, [low.path, high.path], labels=["low penalty", "high penalty"])
        >>> [t.get_text() for t in ax.get_legend().get_texts()][-4:]
        ['low penalty (5 steps)', 'high penalty (5 steps)', 'start', 'goal']
    """
    data = path_plot_data(maze, paths, labels)
    return draw_path_plot(data, ax=ax, title=title)


def draw_path_plot(data: PathPlotData, ax: Axes | None = None, title: str | None = None) -> Axes:
    """Draw :class:`PathPlotData` (the renderer behind :func:`plot_path`).

    Example:
        >>> from mazeplan import parse_text
        >>> m = parse_text("S.G")
        >>> draw_path_plot(path_plot_data(m, [(0, 0), (0, 1), (0, 2)]), title="").get_title()
        ''
    """
    shape = data.shape
    ax = _draw.new_axes(ax, shape)
    styles = terrain_styles(data.legend)
    terrain = np.asarray(data.terrain)
    ax.imshow(np.ones(shape + (3,)), extent=_draw.extent(shape), interpolation="nearest", zorder=0)
    _draw.draw_solid(ax, terrain, styles, zorder=1)
    shown, hatched = _draw.draw_terrain(ax, terrain, styles, zorder=2, fill_alpha=0.3)
    present = set(np.unique(terrain).tolist())
    handles: list[Artist] = [*_draw.terrain_handles([s for s in styles if not s.passable and s.code in present])]
    handles += _draw.terrain_handles(shown, fill_alpha=0.3, hatched=hatched)
    n = len(data.lines)
    width = float(np.clip(_draw.cell_points(ax, shape) / 7.0, 1.2, 3.5))
    for i, (xy, label, steps) in enumerate(zip(data.lines, data.labels, data.steps)):
        offset = 0.0 if n == 1 else (i - (n - 1) / 2) * min(0.5 / n, 0.15)  # overlapping paths stay visible
        color = PATH_COLORS[i % len(PATH_COLORS)]
        handles.append(_draw.draw_line(ax, xy + offset, color, width, "white", f"{label} ({steps} steps)",
                                       4 + i / 100))
    handles += _draw.draw_endpoints(ax, data.start, data.goal, shape, zorder=6)
    _draw.finish_axes(ax, shape, data.name if title is None else title)
    _draw.add_legend(ax, handles)
    return ax
