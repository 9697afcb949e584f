"""How mazeplan's plots look: hatches and labels per terrain (its colours from :mod:`mazeplan.palette`), and figure
sizing.

Everything here is plain data (no drawing), so the look can be tested and reused by every renderer.
"""

from __future__ import annotations

from dataclasses import dataclass

from mazeplan.inflation import COST_PREFIX, INSCRIBED
from mazeplan.palette import terrain_colors
from mazeplan.terrain import Legend

#: Colormap of state values (perceptually uniform, readable in grey scale), reversed so that the darker
#: the colour, the higher the value, as in the paper.
VALUE_CMAP = "viridis_r"
#: Fill of walls on a value heatmap: a neutral mid grey, outside the value colormap (its dark end, the highest
#: values, would read like the near-black walls of the path plots).
VALUE_WALL_COLOR = "#8c8c8c"
#: Fill of cells whose value is -inf (they cannot reach the goal).
UNREACHABLE_COLOR = "#c9c9c9"
#: Path line on the heatmap (with a dark outline so it reads on every value colour).
PATH_COLOR = "#ffffff"
PATH_OUTLINE = "#111111"
#: Line colours for several paths on one maze (colour-blind safe, none close to the terrain colours).
PATH_COLORS = ("#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#7f7f7f")
#: Policy arrows.
ARROW_COLOR = "#ffffff"
ARROW_EDGE = "#000000"

#: Legend label and hatch of the built-in terrain; their colours, and every other terrain's, are those of
#: :func:`mazeplan.palette.terrain_colors`.
_BUILTIN = {"free": ("free", ""), "wall": ("wall", ""), "speed_bump": ("speed bump", "////"), "oil": ("oil", "xxx")}
#: A robot's footprint (:meth:`Maze.inflated <mazeplan.maze.Maze.inflated>`): the inscribed ring, solid, and every
#: level of the inflation cost as one translucent tint (its effect shows in the values under it).
_FOOTPRINT = {INSCRIBED: ("inscribed (robot radius)", ""), COST_PREFIX: ("inflation cost", "..")}
_CUSTOM_HATCHES = ("\\\\\\\\", "++", "...", "--", "||", "oo")


@dataclass(frozen=True)
class TerrainStyle:
    """How one terrain code is drawn.

    Attributes:
        code: The terrain code in the maze's legend.
        name: The terrain's name.
        label: Text for the plot legend.
        passable: Impassable terrain is drawn as a solid block; passable terrain other than
            ``free`` as a hatch over the value colour.
        color: Fill (impassable) or hatch and outline colour (passable).
        hatch: Matplotlib hatch pattern, ``""`` for none.
    """

    code: int
    name: str
    label: str
    passable: bool
    color: str
    hatch: str


def terrain_styles(legend: Legend) -> tuple[TerrainStyle, ...]:
    """The style of every terrain code of ``legend``, in code order.

    Built-in terrain has fixed styles; custom terrain cycles through further colours and hatches.

    Example:
        >>> from mazeplan.terrain import Legend
        >>> [(s.label, s.hatch) for s in terrain_styles(Legend.default())]
        [('free', ''), ('wall', ''), ('speed bump', '////'), ('oil', 'xxx')]
    """
    styles = []
    custom = 0
    for code, (t, color) in enumerate(zip(legend.terrains, terrain_colors(legend))):
        if t.name in _BUILTIN:
            label, hatch = _BUILTIN[t.name]
        elif t.name == INSCRIBED or t.name.startswith(COST_PREFIX):
            label, hatch = _FOOTPRINT[INSCRIBED if t.name == INSCRIBED else COST_PREFIX]
        elif t.passable:
            label, hatch = t.name.replace("_", " "), _CUSTOM_HATCHES[custom % len(_CUSTOM_HATCHES)]
            custom += 1
        else:
            label, hatch = t.name.replace("_", " "), ""
        styles.append(TerrainStyle(code, t.name, label, t.passable, color, hatch))
    return tuple(styles)


def figure_size(shape: tuple[int, int], side: float = 7.0, extra_width: float = 0.0,
                extra_height: float = 0.0) -> tuple[float, float]:
    """Figure size in inches for a maze of ``shape`` (rows, cols): its longer side is ``side``.

    Example:
        >>> figure_size((10, 20))
        (7.0, 3.5)
    """
    h, w = shape
    longest = max(h, w)
    width = max(side * w / longest, 2.0)
    height = max(side * h / longest, 2.0)
    return (round(width + extra_width, 3), round(height + extra_height, 3))


#: One (marker, line style) per series, so that no series hides another where they coincide.
SERIES_STYLES = (("o", "-"), ("s", "--"), ("^", "-."), ("D", ":"), ("v", (0, (5, 1, 1, 1))), ("x", (0, (1, 1))))


def series_style(i: int) -> dict[str, object]:
    """Matplotlib keywords of series ``i``: its marker, line style, and a marker size that shrinks
    with ``i`` so that a later series shows inside an earlier one at the same point.

    Example:
        >>> series_style(0)["marker"], series_style(1)["linestyle"]
        ('o', '--')
    """
    marker, line = SERIES_STYLES[i % len(SERIES_STYLES)]
    return {"marker": marker, "linestyle": line, "markersize": max(9.0 - 1.2 * i, 3.0), "markerfacecolor": "none",
            "markeredgewidth": 1.3}
