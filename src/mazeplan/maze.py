"""The Maze: a terrain grid with a start and a goal."""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Protocol

import numpy as np

from mazeplan.errors import MazeplanError
from mazeplan.jupyter import NotebookPNG
from mazeplan.terrain import Legend

Cell = tuple[int, int]


class Metric(Protocol):
    """Where cells lie in metres (what :meth:`Maze.inflated` needs of a map frame)."""

    @property
    def resolution(self) -> float:
        """Metres per cell."""

    def xy(self, cell: Cell) -> tuple[float, float]:
        """The centre of ``cell`` in metres."""


@dataclass(frozen=True, eq=False)
class Maze(NotebookPNG):
    """A grid map with start and goal. Rows and columns count from 0 at the top left.

    Attributes:
        terrain: Terrain code of each cell, codes index ``legend``.  # [H, W] int8
        start: The start cell (row, col).
        goal: The goal cell (row, col).
        legend: Code -> :class:`~mazeplan.terrain.Terrain`.
        name: A label for reports.

    Example:
        >>> import numpy as np
        >>> m = Maze(np.zeros((3, 4), dtype=np.int8), start=(0, 0), goal=(2, 3))
        >>> m.shape, m.passable.sum()
        ((3, 4), np.int64(12))
    """

    terrain: np.ndarray  # [H, W] int8 terrain codes
    start: Cell
    goal: Cell
    legend: Legend = field(default_factory=Legend.default)
    name: str = "maze"

    def __post_init__(self) -> None:
        grid = np.asarray(self.terrain)
        if grid.ndim != 2 or grid.shape[0] < 1 or grid.shape[1] < 1:
            raise MazeplanError(f"maze {self.name!r}: terrain must be a non-empty 2-D grid, got shape {grid.shape}")
        if not np.issubdtype(grid.dtype, np.integer):
            raise MazeplanError(f"maze {self.name!r}: terrain codes must be integers, got {grid.dtype}")
        if grid.size and (grid.min() < 0 or grid.max() >= len(self.legend)):
            raise MazeplanError(
                f"maze {self.name!r}: terrain codes must be in 0..{len(self.legend) - 1}"
            )
        grid = grid.astype(np.int8 if len(self.legend) <= 127 else np.int16, copy=True)
        grid.setflags(write=False)
        object.__setattr__(self, "terrain", grid)
        object.__setattr__(self, "start", self._check_cell("start", self.start))
        object.__setattr__(self, "goal", self._check_cell("goal", self.goal))

    def _check_cell(self, what: str, cell: Cell) -> Cell:
        try:
            r, c = (int(x) for x in cell)
        except (TypeError, ValueError):
            raise MazeplanError(f"maze {self.name!r}: {what} must be (row, col), got {cell!r}") from None
        h, w = self.terrain.shape
        if not (0 <= r < h and 0 <= c < w):
            raise MazeplanError(f"maze {self.name!r}: {what} {(r, c)} is outside the {h} x {w} grid")
        t = self.legend[int(self.terrain[r, c])]
        if not t.passable:
            raise MazeplanError(f"maze {self.name!r}: {what} {(r, c)} is on impassable terrain {t.name!r}")
        return (r, c)

    @property
    def shape(self) -> tuple[int, int]:
        """(rows, cols)."""
        return self.terrain.shape  # type: ignore[return-value]

    @property
    def passable(self) -> np.ndarray:
        """Which cells can be entered.  # [H, W] bool"""
        table = np.array([t.passable for t in self.legend.terrains], dtype=bool)
        return table[self.terrain]

    def terrain_name(self, cell: Cell) -> str:
        """Name of the terrain at ``cell``."""
        return self.legend[int(self.terrain[cell])].name

    def counts(self) -> dict[str, int]:
        """Number of cells of each terrain type, by name."""
        n = np.bincount(self.terrain.ravel(), minlength=len(self.legend))
        return {t.name: int(k) for t, k in zip(self.legend.terrains, n)}

    def with_endpoints(self, start: Cell | None = None, goal: Cell | None = None) -> Maze:
        """A copy with another start and/or goal."""
        return replace(self, start=start or self.start, goal=goal or self.goal)

    def inflated(self, radius: float, *, inflation_radius: float | None = None, cost_scaling: float = 10.0,
                 cost_weight: float = 2.0, frame: Metric | None = None) -> Maze:
        """This maze for a circular robot of ``radius``, by Nav2's costmap rules (:mod:`mazeplan.inflation`).

        Every cell whose centre is within ``radius`` of an impassable cell's centre becomes the impassable
        terrain ``inscribed``; with ``inflation_radius``, free cells out to it get Nav2's inflation cost as
        terrain ``inflation_<cost>`` (penalty ``-cost_weight * cost / 252``). The map's edge is no obstacle.

        Args:
            radius: The robot's radius, in cells (in metres with ``frame``).
            inflation_radius: Where the cost layer ends (None: no cost layer); Nav2's default is 0.55 m.
            cost_scaling: Nav2's ``cost_scaling_factor`` (per cell, or per metre with ``frame``; default 10.0).
            cost_weight: The penalty of entering a cell of cost 252 (2.0, Smac Planner 2D's default weight).
            frame: A metric frame (a ROS map's :class:`~mazeplan.formats.frame.MapFrame`): radii in metres,
                messages with positions in metres.

        Raises:
            MazeplanError: The start or goal within ``radius`` of an obstacle, or a goal the robot cannot reach
                although a point could (the message names the narrowest passage).

        Example:
            >>> from mazeplan import parse_text
            >>> m = parse_text("S....\\n...#.\\n.....\\n....G").inflated(1.0)
            >>> m.counts()["inscribed"], m.terrain_name((1, 4)), m.passable[2, 2]
            (4, 'inscribed', np.True_)
        """
        from mazeplan.inflation import inflate

        unit = "cells" if frame is None else "m"

        def where(cell: Cell) -> str:
            return "" if frame is None else " at ({:g}, {:g}) m".format(*(round(v, 3) for v in frame.xy(cell)))

        try:
            terrain, legend = inflate(self.terrain, self.legend, self.start, self.goal, radius,
                                      inflation_radius=inflation_radius, cost_scaling=cost_scaling,
                                      cost_weight=cost_weight, resolution=1.0 if frame is None else frame.resolution,
                                      unit=unit, where=where)
        except MazeplanError as err:
            raise MazeplanError(f"maze {self.name!r}: {err}") from None
        return replace(self, terrain=terrain, legend=legend)

    def check_apart(self) -> Maze:
        """This maze, or a clear error if its start is its goal (nothing to plan: every planner refuses it).

        Example:
            >>> Maze(np.zeros((1, 2), dtype=np.int8), (0, 0), (0, 0)).check_apart()
            Traceback (most recent call last):
            ...
            mazeplan.errors.MazeplanError: maze 'maze': start and goal are the same cell (0, 0)
        """
        if self.start == self.goal:
            raise MazeplanError(f"maze {self.name!r}: start and goal are the same cell {self.start}")
        return self


    def __eq__(self, other: object) -> bool:
        return (
            isinstance(other, Maze)
            and self.start == other.start
            and self.goal == other.goal
            and self.legend == other.legend
            and np.array_equal(self.terrain, other.terrain)
        )

    def __hash__(self) -> int:
        return hash((self.start, self.goal, self.legend, self.terrain.tobytes(), self.terrain.shape))
