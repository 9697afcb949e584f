"""A circular robot's footprint on a grid, by the rules of Nav2's costmap (``costmap_2d``'s inflation layer).

Distances are Euclidean, between cell centres, to the nearest impassable cell (an occupied cell, or an
unknown one read as wall), by an exact distance transform (:func:`scipy.ndimage.distance_transform_edt`).
The costs are those of Nav2's ``InflationLayer::computeCost`` for a cell at distance ``d``:

* 254 (lethal) on the obstacle itself;
* 253 (inscribed) where ``0 < d <= robot_radius``: the robot's centre there puts its body into the
  obstacle, so these cells become impassable (the terrain :data:`INSCRIBED`);
* ``int(252 * exp(-cost_scaling * (d - robot_radius)))`` for ``robot_radius < d <= inflation_radius``
  (Nav2's defaults: ``inflation_radius`` 0.55 m, ``cost_scaling_factor`` 10.0), else 0.

The cost layer is carried by the terrain: a free cell of cost ``c`` (1..252) gets the terrain
``inflation_<c>``, whose penalty (the reward on entering it) is ``-cost_weight * c / 252``. With the
default step reward (-1 per unit of move length) and ``cost_weight`` 2, a move into a cell of cost ``c``
costs ``1 + 2 c / 252`` moves' worth, the weight Smac Planner 2D gives the cost of the cell it enters
(its ``cost_travel_multiplier``, default 2.0; Smac multiplies the sum by the move's length, mazeplan adds
the penalty once per cell entered). Terrain other than free (speed bumps, oil, custom terrain) keeps its
own terrain and penalty in the cost band; within the robot's radius it becomes inscribed like any cell.

The map's edge is not an obstacle (as in Nav2, where cells off the map do not inflate): a robot may
plan along the border of a map whose edge has no wall. Maps from SLAM are framed by unknown cells,
which are walls by default and so inflate.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from mazeplan.errors import MazeplanError
from mazeplan.terrain import Legend, Terrain

Cell = tuple[int, int]
#: Nav2's costmap values.
LETHAL, INSCRIBED_COST, MAX_NON_OBSTACLE = 254, 253, 252
#: The terrain of the cells within the robot's radius of an obstacle (impassable).
INSCRIBED = "inscribed"
#: Prefix of the terrain names of the cost layer: ``inflation_<cost>``.
COST_PREFIX = "inflation_"
_INSCRIBED_SYMBOLS = "~^!&=+"


def obstacle_distance(passable: np.ndarray) -> np.ndarray:
    """Distance in cells from each cell's centre to the nearest impassable cell's centre (0 on one, inf
    on a map without any).  # [H, W] float64

    Example:
        >>> obstacle_distance(np.array([[True, True, False]])).tolist()
        [[2.0, 1.0, 0.0]]
    """
    from scipy import ndimage

    free = np.asarray(passable, dtype=bool)
    if free.all():
        return np.full(free.shape, np.inf)
    return np.asarray(ndimage.distance_transform_edt(free), dtype=np.float64)


def nav2_cost(distance: np.ndarray | float, robot_radius: float, inflation_radius: float,
              cost_scaling: float = 10.0) -> np.ndarray:
    """Nav2's inflation cost (0..254) at ``distance`` from an obstacle (same units as the radii).

    Example:
        >>> nav2_cost(np.array([0.0, 0.1, 0.22, 0.3, 0.55, 0.6]), 0.22, 0.55).tolist()
        [254, 253, 253, 113, 9, 0]
    """
    d = np.asarray(distance, dtype=np.float64)
    tol = 1e-9 * max(inflation_radius, robot_radius, 1e-300)  # 0.55 / 0.05 cells is 11.000000000000002
    band = np.floor(MAX_NON_OBSTACLE * np.exp(-cost_scaling * np.maximum(d - robot_radius, 0.0)))
    cost = np.where(d <= inflation_radius + tol, band, 0.0)
    cost = np.where(d <= robot_radius + tol, INSCRIBED_COST, cost)
    return np.where(d == 0.0, LETHAL, cost).astype(np.uint8)


def check_radii(robot_radius: float, inflation_radius: float | None, cost_scaling: float, cost_weight: float,
                unit: str) -> None:
    """A clear error for a radius, a scaling factor or a weight that is not a usable number."""
    if not (math.isfinite(robot_radius) and robot_radius >= 0):
        raise MazeplanError(f"the robot's radius must be a number >= 0 ({unit}), got {robot_radius}")
    if inflation_radius is not None and not (math.isfinite(inflation_radius) and inflation_radius >= robot_radius):
        raise MazeplanError(f"the inflation radius must be at least the robot's radius {robot_radius:g} {unit}, got "
                            f"{inflation_radius}")
    if not (math.isfinite(cost_scaling) and cost_scaling > 0):
        raise MazeplanError(f"the cost scaling factor must be a positive number, got {cost_scaling}")
    if not (math.isfinite(cost_weight) and cost_weight >= 0):
        raise MazeplanError(f"the cost weight must be a number >= 0, got {cost_weight}")


def inflate(terrain: np.ndarray, legend: Legend, start: Cell, goal: Cell, robot_radius: float, *,
            inflation_radius: float | None = None, cost_scaling: float = 10.0, cost_weight: float = 2.0,
            resolution: float = 1.0, unit: str = "cells",
            where: Callable[[Cell], str] | None = None) -> tuple[np.ndarray, Legend]:
    """The terrain and legend of a maze inflated for a robot (see the module's rules); radii in ``unit``.

    Args:
        terrain: Terrain codes.  # [H, W]
        legend: Their legend.
        start: The start cell, which must stay farther than ``robot_radius`` from every obstacle.
        goal: The goal cell, likewise.
        robot_radius: The robot's (inscribed) radius.
        inflation_radius: Where the cost layer ends (None: no cost layer).
        cost_scaling: Nav2's ``cost_scaling_factor`` (per unit).
        cost_weight: The penalty of entering a cell of cost 252 (see the module docstring).
        resolution: Units per cell (metres on a ROS map, 1 for cells).
        unit: The unit's name, for messages.
        where: Describes a cell for messages (e.g. its position in metres).

    Raises:
        MazeplanError: The start or goal within the radius of an obstacle, or a goal the robot cannot
            reach although a point could (the message names the narrowest passage on the way).
    """
    check_radii(robot_radius, inflation_radius, cost_scaling, cost_weight, unit)
    if INSCRIBED in legend.names:
        raise MazeplanError("the maze is already inflated (it has inscribed cells); inflate the original maze")
    table = np.array([t.passable for t in legend.terrains], dtype=bool)
    passable = table[terrain]
    d = obstacle_distance(passable) * resolution
    describe = where or (lambda cell: "")
    for what, cell in (("start", start), ("goal", goal)):
        if d[cell] <= robot_radius:
            raise MazeplanError(f"the {what} {cell}{describe(cell)} is {d[cell]:.3g} {unit} from an obstacle; the "
                                f"robot's radius is {robot_radius:g} {unit}")
    cost = nav2_cost(d, robot_radius, robot_radius if inflation_radius is None else inflation_radius, cost_scaling)
    inscribed = passable & (cost == INSCRIBED_COST)
    _check_door(passable, inscribed, d, start, goal, robot_radius, unit, describe)
    free_code = legend.code("free") if "free" in legend.names else -1
    band = (terrain == free_code) & (cost > 0) & (cost <= MAX_NON_OBSTACLE)
    levels = np.unique(cost[band]).tolist()
    symbols = _symbols(legend, len(levels))
    added = [Terrain(INSCRIBED, symbols[0], passable=False)] + [
        Terrain(f"{COST_PREFIX}{c}", s, penalty=-cost_weight * c / MAX_NON_OBSTACLE)
        for c, s in zip(levels, symbols[1:])]
    out_legend = Legend([*legend.terrains, *added])
    code_of_cost = np.zeros(MAX_NON_OBSTACLE + 1, dtype=np.int64)
    code_of_cost[levels] = np.arange(len(legend) + 1, len(legend) + 1 + len(levels))
    out = terrain.astype(np.int16 if len(out_legend) > 127 else np.int8)
    out[inscribed] = len(legend)
    out[band] = code_of_cost[cost[band]]
    return out, out_legend


def _symbols(legend: Legend, levels: int) -> list[str]:
    """An unused symbol for the inscribed terrain, then one per cost level (Latin letters from U+0100)."""
    used = {t.symbol for t in legend.terrains}
    first = next((s for s in _INSCRIBED_SYMBOLS if s not in used), None)
    pool = (chr(c) for c in range(0x100, 0x2000) if chr(c).isprintable() and chr(c) not in used)
    return [first or next(pool)] + [next(pool) for _ in range(levels)]


def _check_door(passable: np.ndarray, inscribed: np.ndarray, d: np.ndarray, start: Cell, goal: Cell,
                robot_radius: float, unit: str, describe: Callable[[Cell], str]) -> None:
    """A clear error when inflation cuts the goal off from the start, naming the narrowest passage (the cell
    where the widest way from start to goal comes closest to an obstacle)."""
    from scipy import ndimage

    def joined(open_cells: np.ndarray) -> bool:
        labels, _ = ndimage.label(open_cells)  # 4-neighbours: 8-connected moves never cut corners
        return bool(labels[start] == labels[goal] != 0)

    if joined(passable & ~inscribed) or not joined(passable):
        return
    levels = np.unique(d[passable & inscribed])
    lo, hi = 0, len(levels) - 1  # joined at levels[lo]; not joined above levels[hi]
    while lo < hi:
        mid = (lo + hi + 1) // 2
        if joined(passable & (d >= levels[mid])):
            lo = mid
        else:
            hi = mid - 1
    width = float(levels[lo])
    labels, _ = ndimage.label(passable & (d >= width))
    narrow = (labels == labels[start]) & (d == width)
    above, _ = ndimage.label(passable & (d > width))
    gaps, _ = ndimage.label(narrow)
    touching = [set(np.unique(gaps[ndimage.binary_dilation(above == above[c]) & narrow]).tolist())
                for c in (start, goal)]
    door = sorted(touching[0] & touching[1]) or sorted(touching[0]) or sorted(set(np.unique(gaps[narrow]).tolist()))
    first = np.argwhere(gaps == door[0])[0]
    cell = (int(first[0]), int(first[1]))
    raise MazeplanError(f"the robot cannot reach the goal {goal}: the widest way from the start passes cell {cell}"
                        f"{describe(cell)} only {width:.3g} {unit} from an obstacle (a passage narrower than the "
                        f"robot's diameter {2 * robot_radius:g} {unit}); the robot's radius is {robot_radius:g} "
                        f"{unit}")
