"""mazeplan's colours, defined once: each terrain's, the start's and the goal's, as the plots
(:mod:`mazeplan.plot.style`), the gymnasium environment's rendering (:mod:`mazeplan.gym`) and a ROS map's terrain
layer (:mod:`mazeplan.formats.ros.terrain_layer`) all draw them. Colours are ``#rrggbb`` (``#rrggbbaa`` where
translucent); :func:`rgb` gives the RGB bytes of one, over a background."""

from __future__ import annotations

from mazeplan.inflation import COST_PREFIX, INSCRIBED
from mazeplan.terrain import Legend

#: Colour of each built-in terrain and of a robot's inscribed footprint.
TERRAIN_COLORS = {"free": "#ffffff", "wall": "#1c1c24", "speed_bump": "#ff8c00", "oil": "#ff33cc",
                  INSCRIBED: "#e07b7b"}
#: Colour of every level of an inflation cost (terrain ``inflation_<cost>``): a translucent tint, so that the values
#: under it show.
COST_COLOR = "#ff980055"
#: Other passable terrain, in the order of its codes.
CUSTOM_COLORS = ("#00e5ff", "#ff3d00", "#76ff03", "#ffea00", "#a1887f", "#b388ff")
#: Other impassable terrain, in the order of its codes.
IMPASSABLE_COLORS = ("#4a4a55", "#6b4f3a", "#37474f")
#: Start and goal markers.
START_COLOR = "#00c853"
GOAL_COLOR = "#ff1744"


def terrain_colors(legend: Legend) -> tuple[str, ...]:
    """The colour of every terrain code of ``legend``, in code order: built-in terrain and a robot's footprint their
    own (:data:`TERRAIN_COLORS`, :data:`COST_COLOR`), other terrain the next of :data:`CUSTOM_COLORS` (passable) or
    :data:`IMPASSABLE_COLORS`.

    Example:
        >>> from mazeplan.terrain import Legend, Terrain
        >>> terrain_colors(Legend.default().extended([Terrain("mud", "m")]))
        ('#ffffff', '#1c1c24', '#ff8c00', '#ff33cc', '#00e5ff')
    """
    colors = []
    custom = impassable = 0
    for t in legend.terrains:
        if t.name in TERRAIN_COLORS:
            colors.append(TERRAIN_COLORS[t.name])
        elif t.name.startswith(COST_PREFIX):
            colors.append(COST_COLOR)
        elif t.passable:
            colors.append(CUSTOM_COLORS[custom % len(CUSTOM_COLORS)])
            custom += 1
        else:
            colors.append(IMPASSABLE_COLORS[impassable % len(IMPASSABLE_COLORS)])
            impassable += 1
    return tuple(colors)


def rgb(color: str, under: str = TERRAIN_COLORS["free"]) -> tuple[int, int, int]:
    """The RGB bytes of ``color`` (``#rrggbb``, or ``#rrggbbaa`` laid over ``under``).

    Example:
        >>> rgb("#ff8c00"), rgb(COST_COLOR)
        ((255, 140, 0), (255, 221, 170))
    """
    top = [int(color[i:i + 2], 16) for i in range(1, len(color), 2)]
    alpha = top[3] / 255 if len(top) == 4 else 1.0
    back = rgb(under) if len(top) == 4 else (0, 0, 0)
    r, g, b = (round(alpha * c + (1 - alpha) * u) for c, u in zip(top[:3], back))
    return r, g, b


__all__ = ["COST_COLOR", "CUSTOM_COLORS", "GOAL_COLOR", "IMPASSABLE_COLORS", "START_COLOR", "TERRAIN_COLORS", "rgb",
           "terrain_colors"]
