"""State-value heatmaps (the paper's Figures 4-8): data first, then a thin matplotlib renderer.

:func:`heatmap_data` turns a solved maze into plain arrays (:class:`HeatmapData`);
:func:`arrow_field` picks which policy arrows to draw; :func:`plot_value_heatmap` only draws.

Grid arrays are [H, W] with row 0 at the top. Arrow components follow the screen:
``dx`` is the column step of the move (right positive), ``dy`` its upward step (up positive).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

import numpy as np
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.colors import Normalize
from matplotlib.patches import Patch, Rectangle

from mazeplan.errors import MazeplanError
from mazeplan.maze import Cell
from mazeplan.mdp.grid import GridMDP
from mazeplan.planning import Plan
from mazeplan.plot import _draw
from mazeplan.plot.path import path_xy
from mazeplan.plot.style import (
    ARROW_COLOR,
    ARROW_EDGE,
    PATH_COLOR,
    PATH_OUTLINE,
    UNREACHABLE_COLOR,
    VALUE_CMAP,
    VALUE_WALL_COLOR,
    terrain_styles,
)
from mazeplan.rollout import GridPath
from mazeplan.solve import Solution
from mazeplan.terrain import Legend

#: Mazes with a side longer than this get no arrows unless ``arrows=True``.
AUTO_ARROW_LIMIT = 64
#: At most this many arrows along each side; larger mazes are thinned.
MAX_ARROWS_PER_SIDE = 40


def _same(a: object, b: object) -> bool:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        nan_ok = a.dtype.kind in "fc" and b.dtype.kind in "fc"
        return a.shape == b.shape and bool(np.array_equal(a, b, equal_nan=nan_ok))
    return a == b


def _frozen(x: np.ndarray) -> np.ndarray:
    x = np.array(x)
    x.setflags(write=False)
    return x


@dataclass(frozen=True, eq=False)
class HeatmapData:
    """Everything a value heatmap shows, as plain arrays. Equal when all fields are (NaN equals NaN).

    Attributes:
        values: State value of each cell; NaN on impassable cells, -inf on cells that cannot
            reach the goal (gamma = 1).  # [H, W] float64
        dx: Column step of the policy's move (right positive); NaN where no arrow is drawn
            (impassable, terminal and unreachable cells).  # [H, W] float64
        dy: Row step of the move, up positive (so -d_row); NaN where ``dx`` is.  # [H, W] float64
        terrain: Terrain code of each cell.  # [H, W] int
        unreachable: Passable cells that cannot surely reach the goal.  # [H, W] bool
        legend: The maze's terrain legend (code -> Terrain).
        start: Start cell (row, col).
        goal: Goal cell (row, col).
        name: The maze's name.
        gamma: Discount factor of the MDP.
    """

    values: np.ndarray  # [H, W]
    dx: np.ndarray  # [H, W]
    dy: np.ndarray  # [H, W]
    terrain: np.ndarray  # [H, W]
    unreachable: np.ndarray  # [H, W]
    legend: Legend
    start: Cell
    goal: Cell
    name: str = "maze"
    gamma: float = 1.0

    @property
    def shape(self) -> tuple[int, int]:
        """(rows, cols)."""
        return self.values.shape  # type: ignore[return-value]

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, HeatmapData):
            return NotImplemented
        return all(_same(getattr(self, f.name), getattr(other, f.name)) for f in fields(self))


def heatmap_data(source: Plan | GridMDP, solution: Solution | None = None) -> HeatmapData:
    """The plotted data of a solved maze: ``heatmap_data(plan)`` or ``heatmap_data(mdp, solution)``.

    Args:
        source: A :class:`~mazeplan.planning.Plan`, or the :class:`~mazeplan.mdp.grid.GridMDP` solved.
        solution: The :class:`~mazeplan.solve.Solution` of ``source`` when it is an MDP.

    Returns:
        The value grid, policy arrows, terrain and endpoints.

    Raises:
        MazeplanError: On a wrong combination of arguments, or a solution of another MDP.

    Example:
        >>> from mazeplan import parse_text
        >>> from mazeplan.planning import plan
        >>> d = heatmap_data(plan(parse_text("S.G"), gamma=1.0))
        >>> d.values.tolist(), d.dx.tolist()
        ([[198.0, 199.0, 0.0]], [[1.0, 1.0, nan]])
    """
    if isinstance(source, Plan):
        if solution is not None:
            raise MazeplanError("heatmap_data: pass a Plan alone, or a GridMDP with its Solution, not both")
        mdp, sol = source.mdp, source.solution
    elif isinstance(source, GridMDP):
        if solution is None:
            raise MazeplanError("heatmap_data(mdp, solution): the Solution of the MDP is missing")
        mdp, sol = source, solution
    else:
        raise MazeplanError(f"heatmap_data: expected a Plan or a GridMDP, got {type(source).__name__}")
    n = mdp.n_states
    values = np.asarray(sol.values, dtype=np.float64)
    policy = np.asarray(sol.policy, dtype=np.int64)
    if values.shape != (n,) or policy.shape != (n,):
        raise MazeplanError(f"heatmap_data: the solution has {values.shape[0]} values and {policy.shape[0]} "
                            f"actions, the maze {mdp.maze.name!r} has {n} states")
    if policy.size and policy.max() >= mdp.n_actions:
        raise MazeplanError(f"heatmap_data: policy action {int(policy.max())} out of range for "
                            f"{mdp.n_actions} actions")
    unreachable = np.isneginf(values)
    if np.asarray(sol.unreachable).shape == (n,):
        unreachable = unreachable | np.asarray(sol.unreachable, dtype=bool)
    live = (policy >= 0) & ~unreachable
    live[mdp.goal_state] = False
    moves = np.asarray(mdp.dynamics.moves, dtype=np.float64)  # [A, 2] (d_row, d_col)
    chosen = moves[np.where(live, policy, 0)]
    dx = np.where(live, chosen[:, 1], np.nan)
    dy = np.where(live, 0.0 - chosen[:, 0], np.nan)
    maze = mdp.maze
    return HeatmapData(
        values=_frozen(mdp.to_grid(values, np.nan)),
        dx=_frozen(mdp.to_grid(dx, np.nan)),
        dy=_frozen(mdp.to_grid(dy, np.nan)),
        terrain=_frozen(maze.terrain),
        unreachable=_frozen(mdp.to_grid(unreachable, False).astype(bool)),
        legend=maze.legend,
        start=maze.start,
        goal=maze.goal,
        name=maze.name,
        gamma=float(mdp.gamma),
    )


@dataclass(frozen=True, eq=False)
class ArrowField:
    """The policy arrows to draw: one per kept cell.

    Attributes:
        x: Column of each arrow's cell.  # [N] float64
        y: Row of each arrow's cell.  # [N] float64
        u: Rightward component (unit length).  # [N] float64
        v: Upward component (unit length).  # [N] float64
        stride: Side of the blocks of cells that share one arrow (1: every cell).
    """

    x: np.ndarray  # [N]
    y: np.ndarray  # [N]
    u: np.ndarray  # [N]
    v: np.ndarray  # [N]
    stride: int

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ArrowField):
            return NotImplemented
        return all(_same(getattr(self, f.name), getattr(other, f.name)) for f in fields(self))


def arrow_stride(shape: tuple[int, int], max_per_side: int = MAX_ARROWS_PER_SIDE) -> int:
    """Block side so that at most ``max_per_side`` arrows run along either side of the maze.

    Example:
        >>> arrow_stride((20, 20)), arrow_stride((64, 64)), arrow_stride((200, 100))
        (1, 2, 5)
    """
    if max_per_side < 1:
        raise MazeplanError(f"max_per_side must be at least 1, got {max_per_side}")
    return max(1, math.ceil(max(shape) / max_per_side))


def arrow_field(data: HeatmapData, max_per_side: int = MAX_ARROWS_PER_SIDE) -> ArrowField:
    """Policy arrows, thinned to one per ``stride`` x ``stride`` block on large mazes.

    Each block keeps its first cell (row-major) that has an arrow, so corridors one cell wide
    keep their arrows whatever their offset. Diagonal moves are scaled to unit length.

    Example:
        >>> from mazeplan import parse_text
        >>> from mazeplan.planning import plan
        >>> f = arrow_field(heatmap_data(plan(parse_text("S.G"), gamma=1.0)))
        >>> f.x.tolist(), f.u.tolist(), f.stride
        ([0.0, 1.0], [1.0, 1.0], 1)
    """
    stride = arrow_stride(data.shape, max_per_side)
    has = ~np.isnan(data.dx)
    rows, cols = np.nonzero(has)  # row-major order
    if stride > 1:
        blocks_per_row = -(-data.shape[1] // stride)
        block = (rows // stride) * blocks_per_row + cols // stride
        _, first = np.unique(block, return_index=True)
        keep = np.sort(first)
        rows, cols = rows[keep], cols[keep]
    u = data.dx[rows, cols]
    v = data.dy[rows, cols]
    norm = np.hypot(u, v)
    norm[norm == 0] = 1.0
    return ArrowField(_frozen(cols.astype(np.float64)), _frozen(rows.astype(np.float64)),
                      _frozen(u / norm), _frozen(v / norm), stride)


def value_range(data: HeatmapData, skip_goal: bool = True) -> tuple[float, float]:
    """(min, max) of the finite values of the cells that can reach the goal: the colour range of
    the heatmap; (0, 1) when there are none.

    Cells walled off from the goal (``data.unreachable``) are left out: their value is only the
    discounted cost of bumping into walls, and an enclosed pocket would stretch the scale until
    every reachable cell has the same colour. The terminal goal has value 0 by convention, not an
    expected return, so it is left out unless ``skip_goal`` is False.

    Example:
        >>> from mazeplan import parse_text
        >>> from mazeplan.planning import plan
        >>> d = heatmap_data(plan(parse_text("S.G"), gamma=1.0))
        >>> value_range(d), value_range(d, skip_goal=False)
        ((198.0, 199.0), (0.0, 199.0))
    """
    keep = np.isfinite(data.values) & ~np.asarray(data.unreachable, dtype=bool)
    if skip_goal:
        keep[data.goal] = False
    finite = data.values[keep]
    if finite.size == 0:
        return (0.0, 1.0)
    return (float(finite.min()), float(finite.max()))


def hidden_goal_grid(source: Plan | GridMDP, solution: Solution | None = None) -> np.ndarray:
    """[H, W] bool: the cells the discount hides the goal from (they could reach it, their policy
    circles instead; see :func:`mazeplan.solve.hidden.hidden_goal`), for ``hidden=`` of
    :func:`plot_value_heatmap`.

    Example:
        >>> from mazeplan import parse_text
        >>> from mazeplan.planning import plan
        >>> hidden_goal_grid(plan(parse_text("S.G"), gamma=0.9)).any()
        np.False_
    """
    from mazeplan.solve.hidden import hidden_goal

    mdp, sol = (source.mdp, source.solution) if isinstance(source, Plan) else (source, solution)
    if sol is None:
        raise MazeplanError("hidden_goal_grid needs a Plan, or a GridMDP and its Solution")
    per_state = np.zeros(mdp.n_states, dtype=bool)
    per_state[hidden_goal(mdp, sol).states] = True
    return np.asarray(mdp.to_grid(per_state, fill=False), dtype=bool)


#: Columns per row beyond which a maze is flat: its colour bar goes above it, across (a bar the maze's height
#: would be too short to read).
FLAT = 8


def plot_value_heatmap(data: HeatmapData, ax: Axes | None = None, path: GridPath | None = None,
                       arrows: bool | None = None, title: str | None = None,
                       vlim: tuple[float, float] | None = None, hidden: np.ndarray | None = None) -> Axes:
    """Draw the state-value heatmap with walls, terrain, policy arrows, start, goal and path.

    Args:
        data: From :func:`heatmap_data`.
        ax: Axes to draw on; a new headless figure when None.
        path: A path to overlay as a line (e.g. ``plan.path``).
        arrows: Policy arrows: None draws them on mazes up to ``AUTO_ARROW_LIMIT`` cells a side,
            True always, False never. Large mazes get one arrow per block of cells.
        title: Axes title; a default naming the maze and gamma when None, none when ``""``.
        vlim: Colour limits (low, high), e.g. shared by panels that compare; default
            :func:`value_range`. Cells that cannot reach the goal are grey either way.
        hidden: [H, W] bool from :func:`hidden_goal_grid`: cells the discount hides the goal
            from, drawn hatched.

    Returns:
        The axes drawn on.

    Example:
        >>> from mazeplan import parse_text
        >>> from mazeplan.planning import plan
        >>> p = plan(parse_text("S.b\\n..G", name="demo"), gamma=0.9)
        >>> ax = plot_value_heatmap(heatmap_data(p), path=p.path)
        >>> ax.get_title()
        'demo: state values (gamma = 0.9)'
    """
    shape = data.shape
    ax = _draw.new_axes(ax, shape, extra_width=1.3)
    styles = tuple(replace(st, color=VALUE_WALL_COLOR) if st.name == "wall" else st
                   for st in terrain_styles(data.legend))  # walls in a colour outside the value map
    vmin, vmax = value_range(data) if vlim is None else vlim
    cmap = _value_cmap()
    shown_values = np.where(np.asarray(data.unreachable, dtype=bool), np.nan, data.values)
    image = ax.imshow(np.ma.masked_invalid(shown_values), cmap=cmap, norm=Normalize(vmin, vmax),
                      extent=_draw.extent(shape), interpolation="nearest", zorder=1)
    _draw.draw_solid(ax, np.asarray(data.terrain), styles, zorder=2)
    ax.add_patch(Rectangle((data.goal[1] - 0.5, data.goal[0] - 0.5), 1.0, 1.0, facecolor="white",
                           edgecolor="none", zorder=1.5))  # terminal: no value to show
    shown, hatched = _draw.draw_terrain(ax, np.asarray(data.terrain), styles, zorder=3)
    fig = ax.get_figure()
    if fig is not None and shape[0] * FLAT < shape[1]:  # a flat maze: a bar as tall as it would be unreadable
        fig.colorbar(image, ax=ax, location="top", shrink=0.5, aspect=30, label="state value")
    elif fig is not None:
        cax = ax.inset_axes((1.03, 0.0, 0.04, 1.0))  # as tall as the maze, whatever its aspect
        fig.colorbar(image, cax=cax, label="state value")
    draw_arrows = max(shape) <= AUTO_ARROW_LIMIT if arrows is None else arrows
    if draw_arrows:
        _draw_arrows(ax, arrow_field(data), shape)
    handles: list[Artist] = []
    present = set(np.unique(np.asarray(data.terrain)).tolist())
    solid = [s for s in styles if not s.passable and s.code in present]
    handles += _draw.terrain_handles(solid) + _draw.terrain_handles(shown, hatched=hatched)
    if data.unreachable.any():
        handles.append(Patch(facecolor=UNREACHABLE_COLOR, edgecolor="#888888", label="cannot reach goal"))
    if hidden is not None and np.asarray(hidden).any():
        ax.contourf(np.arange(shape[1]), np.arange(shape[0]), np.asarray(hidden, dtype=float), levels=[0.5, 1.5],
                    colors="none", hatches=["////"], zorder=4)  # cell (r, c) at x = c, y = r
        handles.append(Patch(facecolor="none", edgecolor="#444444", hatch="////", label="goal hidden by discount"))
    if path is not None:
        xy = path_xy(path)
        width = float(np.clip(_draw.cell_points(ax, shape) / 6.0, 1.2, 3.0))
        handles.append(_draw.draw_line(ax, xy, PATH_COLOR, width, PATH_OUTLINE, f"path ({path.steps} steps)", 5))
    handles += _draw.draw_endpoints(ax, data.start, data.goal, shape, zorder=6)
    if title is None:
        title = f"{data.name}: state values (gamma = {data.gamma:g})"
    _draw.finish_axes(ax, shape, title)
    _draw.add_legend(ax, handles)
    return ax


def _value_cmap():  # type: ignore[no-untyped-def]
    from matplotlib import colormaps

    return colormaps[VALUE_CMAP].with_extremes(bad=UNREACHABLE_COLOR)


def _draw_arrows(ax: Axes, field: ArrowField, shape: tuple[int, int]) -> None:
    if field.x.size == 0:
        return
    length = 0.62 if field.stride == 1 else 0.75 * field.stride
    cell = _draw.cell_points(ax, shape)
    ax.quiver(field.x, field.y, field.u * length, field.v * length, angles="uv", scale_units="xy", scale=1.0,
              pivot="middle", color=ARROW_COLOR, edgecolor=ARROW_EDGE, linewidth=0.5 if cell > 12 else 0.3,
              width=0.12 * length / max(shape[1], 1), headwidth=3.2, headlength=3.0, headaxislength=2.7,
              zorder=4)
