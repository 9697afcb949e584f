"""Where a maze's cells lie in metres: a map frame after ROS's ``nav_msgs/MapMetaData``.

The origin is the pose (x, y, yaw) of the lower-left corner of the map's lower-left cell; a cell is
``resolution`` metres wide; x grows along the columns, y up the rows. Maze rows count from the top,
so maze row 0 is the map's highest row of cells.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from mazeplan.errors import MazeplanError
from mazeplan.maze import Cell

Pose2D = tuple[float, float, float]


@dataclass(frozen=True)
class MapFrame:
    """The metric frame of a ``rows`` x ``cols`` grid.

    Attributes:
        rows: Number of cell rows.
        cols: Number of cell columns.
        resolution: Metres per cell.
        origin: (x, y, yaw) of the lower-left corner of the lower-left cell, in metres and radians.
        frame_id: The frame's name in ROS messages.

    Example:
        >>> f = MapFrame(rows=4, cols=5, resolution=0.5, origin=(-1.0, 2.0, 0.0))
        >>> f.xy((3, 0)), f.cell(-0.9, 2.1), f.cell(*f.xy((1, 4)))
        ((-0.75, 2.25), (3, 0), (1, 4))
    """

    rows: int
    cols: int
    resolution: float = 1.0
    origin: Pose2D = (0.0, 0.0, 0.0)
    frame_id: str = "map"

    def __post_init__(self) -> None:
        if not (math.isfinite(self.resolution) and self.resolution > 0):
            raise MazeplanError(f"a map's resolution must be a positive number of metres, got {self.resolution}")
        if len(self.origin) != 3 or not all(math.isfinite(v) for v in self.origin):
            raise MazeplanError(f"a map's origin must be three finite numbers [x, y, yaw], got {list(self.origin)}")
        object.__setattr__(self, "origin", tuple(float(v) for v in self.origin))

    @classmethod
    def of_maze(cls, shape: tuple[int, int]) -> MapFrame:
        """The frame of a maze file: 1 m cells, origin at the grid's lower-left corner."""
        return cls(rows=shape[0], cols=shape[1])

    def xy_array(self, cells: Sequence[Cell]) -> np.ndarray:
        """Map coordinates of the centres of ``cells`` (row, col).  # [N, 2] float64 (x, y)"""
        rc = np.asarray(cells, dtype=np.float64).reshape(-1, 2)
        u = (rc[:, 1] + 0.5) * self.resolution
        v = (self.rows - rc[:, 0] - 0.5) * self.resolution
        x0, y0, yaw = self.origin
        c, s = math.cos(yaw), math.sin(yaw)
        return np.column_stack([x0 + c * u - s * v, y0 + s * u + c * v])

    def xy(self, cell: Cell) -> tuple[float, float]:
        """Map coordinates (x, y) of the centre of ``cell``."""
        x, y = self.xy_array([cell])[0]
        return (round(float(x), 12), round(float(y), 12))

    def cell(self, x: float, y: float) -> Cell:
        """The cell (row, col) holding the point (x, y); a clear error when it lies outside the map."""
        x0, y0, yaw = self.origin
        c, s = math.cos(yaw), math.sin(yaw)
        dx, dy = x - x0, y - y0
        u, v = (c * dx + s * dy) / self.resolution, (-s * dx + c * dy) / self.resolution
        col, up = math.floor(u), math.floor(v)
        if not (0 <= col < self.cols and 0 <= up < self.rows):
            raise MazeplanError(f"the point ({x:g}, {y:g}) m is outside the map: {self.cols} x {self.rows} cells of "
                                f"{self.resolution:g} m from the origin ({x0:g}, {y0:g})")
        return (self.rows - 1 - up, col)

    def headings(self, cells: Sequence[Cell]) -> np.ndarray:
        """Yaw of each move along a path, in the map frame; the last cell keeps the last move's.  # [N] float64"""
        xy = self.xy_array(cells)
        if len(xy) < 2:
            return np.zeros(len(xy))
        d = np.diff(xy, axis=0)
        yaw = np.arctan2(d[:, 1], d[:, 0])
        return np.append(yaw, yaw[-1])
