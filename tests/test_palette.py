"""One palette (:mod:`mazeplan.palette`): the plots, the gym environment's frames and a ROS terrain layer give each
terrain the same colour, checked against matplotlib's own reading of the colours."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.colors import to_rgba

from mazeplan import parse_text
from mazeplan.formats.ros.terrain_layer import DEFAULT_COLORS
from mazeplan.gym import MazeEnv
from mazeplan.palette import COST_COLOR, GOAL_COLOR, START_COLOR, TERRAIN_COLORS, rgb, terrain_colors
from mazeplan.plot.style import terrain_styles
from mazeplan.terrain import Terrain


def over_white(color: str) -> tuple[int, int, int]:
    r, g, b, a = to_rgba(color)
    return tuple(round(255 * (a * c + (1 - a))) for c in (r, g, b))  # type: ignore[return-value]


@pytest.mark.parametrize("color", [*TERRAIN_COLORS.values(), COST_COLOR, START_COLOR, GOAL_COLOR, "#00000080"])
def test_rgb_reads_a_colour_as_matplotlib_does(color):
    assert rgb(color) == over_white(color)


def test_the_plots_draw_the_palettes_colours():
    legend = parse_text("S.bo\n#..G").inflated(0.0).legend.extended([Terrain("mud", "m"), Terrain("rock", "r", False)])
    assert [s.color for s in terrain_styles(legend)] == list(terrain_colors(legend))
    assert terrain_colors(legend)[:4] == ("#ffffff", "#1c1c24", "#ff8c00", "#ff33cc")


def test_a_gym_frame_has_the_palettes_colours():
    maze = parse_text("S.bo\n#..G")
    env = MazeEnv(maze, render_mode="rgb_array", cell_pixels=2)
    env.reset(seed=0)
    frame = env.render()
    colors = terrain_colors(maze.legend)
    for (r, c), want in [((0, 2), colors[2]), ((0, 3), colors[3]), ((1, 0), colors[1]), ((1, 3), GOAL_COLOR)]:
        assert tuple(frame[2 * r + 1, 2 * c + 1]) == over_white(want), (r, c)


def test_a_ros_terrain_layer_paints_in_the_palettes_colours():
    assert {n: over_white(TERRAIN_COLORS[n]) for n in ("speed_bump", "oil")} == DEFAULT_COLORS
    assert np.array_equal(np.array(DEFAULT_COLORS["oil"]), [255, 51, 204])
