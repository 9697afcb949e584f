"""Drawing helpers shared by the renderers (thin wrappers over matplotlib; no pyplot).

Cell (row, col) is drawn centred on x = col, y = row with the y axis pointing down, like
``imshow``'s default, so the maze looks as it does in its text file.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib import patheffects
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.collections import PolyCollection
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure, SubFigure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.transforms import offset_copy

from mazeplan.maze import Cell
from mazeplan.palette import GOAL_COLOR, START_COLOR
from mazeplan.plot.style import TerrainStyle, figure_size


def new_axes(ax: Axes | None, shape: tuple[int, int], extra_width: float = 0.0) -> Axes:
    """``ax``, or the axes of a new headless figure sized for a maze of ``shape``."""
    if ax is not None:
        return ax
    fig = Figure(figsize=figure_size(shape, extra_width=extra_width, extra_height=1.0), layout="constrained")
    return fig.add_subplot()


def root_figure(ax: Axes) -> Figure | None:
    """The top-level figure of ``ax`` (through any subfigures), or None."""
    fig: object = ax.figure
    while isinstance(fig, SubFigure):
        fig = fig.figure
    return fig if isinstance(fig, Figure) else None


def extent(shape: tuple[int, int]) -> tuple[float, float, float, float]:
    """imshow extent that puts cell (r, c) at x = c, y = r."""
    h, w = shape
    return (-0.5, w - 0.5, h - 0.5, -0.5)


def cell_points(ax: Axes, shape: tuple[int, int]) -> float:
    """Approximate size of one cell in points (for marker and line widths)."""
    fig = root_figure(ax)
    if fig is None:
        return 10.0
    pos = ax.get_position()
    w_in = pos.width * fig.get_figwidth()
    h_in = pos.height * fig.get_figheight()
    return float(72.0 * min(w_in / shape[1], h_in / shape[0]))


def draw_solid(ax: Axes, terrain: np.ndarray, styles: Sequence[TerrainStyle], zorder: float) -> None:
    """Impassable terrain as solid blocks (one RGBA image; transparent elsewhere)."""
    colors = np.zeros((len(styles), 4))
    for s in styles:
        if not s.passable:
            colors[s.code] = to_rgba(s.color)
    if colors[:, 3].any():
        ax.imshow(colors[terrain], extent=extent(terrain.shape), interpolation="nearest", zorder=zorder)


def cell_squares(cells: np.ndarray) -> np.ndarray:
    """Corners of the unit square around each cell.  # [N, 4, 2] (x, y)"""
    rows, cols = cells[:, 0].astype(float), cells[:, 1].astype(float)
    dx = np.array([-0.5, 0.5, 0.5, -0.5])
    dy = np.array([-0.5, -0.5, 0.5, 0.5])
    return np.stack([cols[:, None] + dx, rows[:, None] + dy], axis=2)


#: Cells smaller than this (in points) get solid terrain colours instead of hatches,
#: which would be invisible there and slow to draw.
HATCH_MIN_POINTS = 9.0


def draw_terrain(ax: Axes, terrain: np.ndarray, styles: Sequence[TerrainStyle], zorder: float,
                 fill_alpha: float = 0.0) -> tuple[list[TerrainStyle], bool]:
    """Passable non-free terrain: hatched, outlined cells when cells are large enough, else solid
    colour. Returns the styles drawn and whether they were hatched."""
    shown = [s for s in styles if s.passable and s.name != "free" and bool((terrain == s.code).any())]
    if not shown:
        return [], True
    cell = cell_points(ax, terrain.shape)
    if cell < HATCH_MIN_POINTS:
        colors = np.zeros((len(styles), 4))
        for s in shown:
            colors[s.code] = to_rgba(s.color)
        ax.imshow(colors[terrain], extent=extent(terrain.shape), interpolation="nearest", zorder=zorder)
        return shown, False
    lw = float(np.clip(cell / 25.0, 0.4, 1.2))
    for s in shown:
        face = to_rgba(s.color, fill_alpha) if fill_alpha else "none"
        coll = PolyCollection(list(cell_squares(np.argwhere(terrain == s.code))), facecolors=face,
                              edgecolors=s.color, linewidths=lw, hatch=s.hatch or None, zorder=zorder)
        ax.add_collection(coll, autolim=False)
    return shown, True


def terrain_handles(shown: Sequence[TerrainStyle], fill_alpha: float = 0.0, hatched: bool = True) -> list[Patch]:
    """Legend entries for the terrain drawn, one per label (the levels of an inflation cost share one)."""
    handles = []
    labels = set()
    for s in shown:
        if s.label in labels:
            continue
        labels.add(s.label)
        if s.passable and hatched:
            face = to_rgba(s.color, fill_alpha) if fill_alpha else "none"
            handles.append(Patch(facecolor=face, edgecolor=s.color, hatch=s.hatch or None, label=s.label))
        else:
            handles.append(Patch(facecolor=s.color, edgecolor=s.color, label=s.label))
    return handles


def draw_line(ax: Axes, xy: np.ndarray, color: str, width: float, outline: str | None, label: str,
              zorder: float) -> Line2D:
    """A polyline through cell centres, optionally with a contrasting outline."""
    effects = [patheffects.Stroke(linewidth=width + 2.0, foreground=outline), patheffects.Normal()] if outline else []
    (line,) = ax.plot(xy[:, 0], xy[:, 1], color=color, linewidth=width, solid_capstyle="round",
                      solid_joinstyle="round", label=label, zorder=zorder, path_effects=effects)
    return line


def draw_endpoints(ax: Axes, start: Cell, goal: Cell, shape: tuple[int, int], zorder: float) -> list[Line2D]:
    """Start (circle) and goal (star) markers, sized to the cells but never tiny."""
    size = float(np.clip(cell_points(ax, shape) * 0.8, 10.0, 16.0))
    (s,) = ax.plot([start[1]], [start[0]], linestyle="none", marker="o", markersize=size * 0.8,
                   markerfacecolor=START_COLOR, markeredgecolor="white", markeredgewidth=1.2, label="start",
                   zorder=zorder)
    (g,) = ax.plot([goal[1]], [goal[0]], linestyle="none", marker="*", markersize=size * 1.15,
                   markerfacecolor=GOAL_COLOR, markeredgecolor="white", markeredgewidth=1.0, label="goal",
                   zorder=zorder)
    return [s, g]


def finish_axes(ax: Axes, shape: tuple[int, int], title: str | None) -> None:
    """Limits, equal aspect, integer ticks, title."""
    h, w = shape
    ax.set_xlim(-0.5, w - 0.5)
    ax.set_ylim(h - 0.5, -0.5)
    ax.set_aspect("equal")
    ax.set_xticks(cell_ticks(w))
    ax.set_yticks(cell_ticks(h))
    ax.set_xlabel("column")
    ax.set_ylabel("row")
    ax.tick_params(labelsize="small")
    if title:
        ax.set_title(title)


def cell_ticks(n: int, most: int = 8) -> list[int]:
    """Ticks for ``n`` cells: whole numbers from 0, at most ``most + 1`` of them, a step of 1, 2 or 5 times a
    power of ten (so that labels never overlap and never fall between cells).

    Example:
        >>> cell_ticks(1), cell_ticks(2), cell_ticks(167)
        ([0], [0, 1], [0, 20, 40, 60, 80, 100, 120, 140, 160])
    """
    step = 1
    while (n - 1) // step > most:
        step = next(k * 10 ** e for e in range(20) for k in (1, 2, 5) if k * 10 ** e > step)
    return list(range(0, n, step))


def add_legend(ax: Axes, handles: Sequence[Artist]) -> None:
    """One legend row (or two) a fixed distance under the axes (clear of the tick labels)."""
    if not handles:
        return
    fig = root_figure(ax)
    anchor = (0.5, -0.1) if fig is None else (0.5, 0.0)
    where = ax.transAxes if fig is None else offset_copy(ax.transAxes, fig=fig, y=-30, units="points")
    ax.legend(handles=list(handles), loc="upper center", bbox_to_anchor=anchor, bbox_transform=where,
              ncol=min(len(handles), 4), frameon=False, fontsize="small", handlelength=1.6, handleheight=1.2,
              borderaxespad=0.0)
