"""Value heatmap: the plotted data by equality against hand-computed cases, the renderer by smoke tests."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest
from matplotlib.axes import Axes
from matplotlib.collections import PolyCollection
from matplotlib.figure import Figure
from matplotlib.quiver import Quiver

from mazeplan import Dynamics, GridMDP, MazeplanError, RewardPolicy, parse_text
from mazeplan.planning import plan
from mazeplan.plot import (
    ArrowField,
    HeatmapData,
    arrow_field,
    arrow_stride,
    heatmap_data,
    plot_value_heatmap,
    terrain_styles,
    value_range,
)
from mazeplan.terrain import Legend

NAN = math.nan
INF = math.inf


def expected(values, dx, dy, terrain, unreachable=None, start=(0, 0), goal=(0, 2), gamma=1.0, legend=None):
    values = np.array(values, dtype=float)
    return HeatmapData(
        values=values,
        dx=np.array(dx, dtype=float),
        dy=np.array(dy, dtype=float),
        terrain=np.array(terrain),
        unreachable=np.zeros(values.shape, bool) if unreachable is None else np.array(unreachable, bool),
        legend=legend or Legend.default(),
        start=start,
        goal=goal,
        name="t",
        gamma=gamma,
    )


def test_corridor_values_and_arrows():
    # step -1 per move, +200 on entering the goal: 199 next to it, 198 one further.
    got = heatmap_data(plan(parse_text("S.G", name="t"), gamma=1.0))
    assert got == expected([[198, 199, 0]], [[1, 1, NAN]], [[0, 0, NAN]], [[0, 0, 0]])


def test_walls_are_nan_and_down_points_down():
    got = heatmap_data(plan(parse_text("S#\n.G", name="t"), gamma=1.0))
    # (0, 0) moves down: d_row = +1, so the upward component is -1; (1, 0) moves right.
    assert got == expected([[198, NAN], [199, 0]], [[0, NAN], [1, NAN]], [[-1, NAN], [0, NAN]],
                           [[0, 1], [0, 0]], goal=(1, 1))


def test_eight_connected_diagonal():
    got = heatmap_data(plan(parse_text("S.\n.G", name="t"), dynamics=Dynamics(connectivity=8), gamma=1.0))
    diag = 200 - math.sqrt(2)
    assert got == expected([[diag, 199], [199, 0]], [[1, 0], [1, NAN]], [[-1, -1], [0, NAN]],
                           [[0, 0], [0, 0]], goal=(1, 1))


def test_unreachable_pocket_at_gamma_one():
    got = heatmap_data(plan(parse_text("S.G#.", name="t"), gamma=1.0))
    assert got == expected([[198, 199, 0, NAN, -INF]], [[1, 1, NAN, NAN, NAN]], [[0, 0, NAN, NAN, NAN]],
                           [[0, 0, 0, 1, 0]], unreachable=[[False, False, False, False, True]])


def test_discounted_values_and_terrain_codes():
    # gamma 0.5: entering the bump costs -1 - 10; the goal is entered from (0, 2) for -1 + 200.
    got = heatmap_data(plan(parse_text("Sb.G", name="t"), gamma=0.5))
    v2 = 199.0
    v1 = -1 + 0.5 * v2
    v0 = -11 + 0.5 * v1
    assert got == expected([[v0, v1, v2, 0]], [[1, 1, 1, NAN]], [[0, 0, 0, NAN]], [[0, 2, 0, 0]],
                           goal=(0, 3), gamma=0.5)


def test_mdp_and_solution_form_equals_plan_form():
    p = plan(parse_text("S..\n.#.\n..G", name="t"), gamma=0.9)
    assert heatmap_data(p.mdp, p.solution) == heatmap_data(p)
    assert heatmap_data(p) != heatmap_data(plan(p.mdp.maze, gamma=0.5))


def test_data_is_read_only():
    d = heatmap_data(plan(parse_text("S.G"), gamma=1.0))
    with pytest.raises(ValueError):
        d.values[0, 0] = 1.0


def test_bad_arguments_are_clear_errors():
    p = plan(parse_text("S.G"), gamma=1.0)
    with pytest.raises(MazeplanError, match="not both"):
        heatmap_data(p, p.solution)
    with pytest.raises(MazeplanError, match="Solution of the MDP is missing"):
        heatmap_data(p.mdp)
    with pytest.raises(MazeplanError, match="expected a Plan or a GridMDP"):
        heatmap_data("maze")  # type: ignore[arg-type]
    other = GridMDP(parse_text("S..G"), gamma=1.0)
    with pytest.raises(MazeplanError, match="has 4 states"):
        heatmap_data(other, p.solution)


def test_arrow_field_every_cell_and_unit_diagonals():
    f = arrow_field(heatmap_data(plan(parse_text("S.\n.G"), dynamics=Dynamics(connectivity=8), gamma=1.0)))
    r = 1 / np.hypot(1.0, 1.0)
    assert f == ArrowField(np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.0, 1.0]), np.array([r, 0.0, 1.0]),
                           np.array([-r, -1.0, 0.0]), 1)


def test_arrow_field_keeps_first_arrow_of_each_block():
    dx = np.full((4, 4), NAN)
    dx[0, 1] = dx[1, 0] = dx[1, 1] = dx[1, 3] = dx[3, 2] = 1.0
    dy = np.where(np.isnan(dx), NAN, 0.0)
    d = expected(np.zeros((4, 4)), dx, dy, np.zeros((4, 4), int), goal=(2, 2))
    f = arrow_field(d, max_per_side=2)
    assert f == ArrowField(np.array([1.0, 3.0, 2.0]), np.array([0.0, 1.0, 3.0]), np.ones(3), np.zeros(3), 2)


def test_arrow_stride():
    assert [arrow_stride((20, 20)), arrow_stride((40, 41)), arrow_stride((64, 64)), arrow_stride((200, 10))] == [
        1, 2, 2, 5]
    with pytest.raises(MazeplanError, match="at least 1"):
        arrow_stride((4, 4), 0)


def test_value_range_leaves_out_the_goal_and_infinities():
    d = heatmap_data(plan(parse_text("S.G#.", name="t"), gamma=1.0))
    assert value_range(d) == (198.0, 199.0)
    assert value_range(d, skip_goal=False) == (0.0, 199.0)
    empty = expected([[-INF, 0]], [[NAN, NAN]], [[NAN, NAN]], [[0, 0]], goal=(0, 1))
    assert value_range(empty) == (0.0, 1.0)


def test_terrain_styles_builtin_and_custom():
    maze = parse_text("%terrain mud m penalty=-3\n%terrain lava l passable=false\nSmlG")
    styles = terrain_styles(maze.legend)
    assert [s.name for s in styles] == ["free", "wall", "speed_bump", "oil", "mud", "lava"]
    assert [s.passable for s in styles] == [True, False, True, True, True, False]
    hatches = [s.hatch for s in styles if s.passable and s.name != "free"]
    assert all(hatches) and len(set(hatches)) == len(hatches)
    colors = [s.color for s in styles]
    assert len(set(colors)) == len(colors)


# ---- renderer ---------------------------------------------------------------------------------------------

MULTI = """\
#########
#S..b...#
#.##o##.#
#...b...#
#.#####.#
#..oo..G#
#########
"""


def legend_texts(ax: Axes) -> list[str]:
    legend = ax.get_legend()
    assert legend is not None
    return [t.get_text() for t in legend.get_texts()]


def quivers(ax: Axes) -> list[Quiver]:
    return [c for c in ax.collections if isinstance(c, Quiver)]


@pytest.mark.parametrize("connectivity", [4, 8])
def test_heatmap_draws_everything(connectivity):
    p = plan(parse_text(MULTI, name="multi"), RewardPolicy.high_penalty(), Dynamics(connectivity=connectivity))
    data = heatmap_data(p)
    ax = plot_value_heatmap(data, path=p.path)
    assert isinstance(ax, Axes)
    assert ax.get_title() == "multi: state values (gamma = 0.95)"
    assert legend_texts(ax) == ["wall", "speed bump", "oil", f"path ({p.path.steps} steps)", "start", "goal"]
    (q,) = quivers(ax)
    assert arrow_field(data).x.size == q.N
    (colorbar,) = ax.child_axes
    assert colorbar.get_ylabel() == "state value"
    path_line = [line for line in ax.lines if line.get_label().startswith("path")][0]
    assert np.array_equal(np.asarray(path_line.get_xydata()), np.array(p.path.cells, float)[:, ::-1])
    hatches = {c.get_hatch() for c in ax.collections if isinstance(c, PolyCollection) and not isinstance(c, Quiver)}
    assert hatches == {"////", "xxx"}


def test_heatmap_on_given_axes_without_arrows_or_title():
    fig = Figure()
    axes = fig.subplots(1, 2)
    p = plan(parse_text(MULTI), gamma=0.9)
    ax = plot_value_heatmap(heatmap_data(p), ax=axes[1], arrows=False, title="")
    assert ax is axes[1]
    assert ax.get_title() == ""
    assert quivers(ax) == []
    assert "path" not in " ".join(legend_texts(ax))


def test_unreachable_pockets_are_grey_and_labelled_at_every_gamma():
    maze = parse_text("#######\n#S..#.#\n#.#.###\n#..G#.#\n#######", name="pockets")
    for gamma in (1.0, 0.9):
        p = plan(maze, gamma=gamma)
        ax = plot_value_heatmap(heatmap_data(p), path=p.path)
        assert "cannot reach goal" in legend_texts(ax)
        shown = ax.images[0].get_array()
        assert shown.mask[1, 5] and shown.mask[3, 5] and not shown.mask[1, 1]


def test_walled_off_pocket_does_not_stretch_the_colour_scale():
    # gamma 0.9: the pocket's value is the discounted cost of bumping, -(1 + 1) / (1 - 0.9) = -20;
    # the farthest reachable cell is 4 moves from the goal: -1 - 0.9 - 0.81 + 0.729 * 199 > 140.
    maze = parse_text("#######\n#S..#.#\n#.#.###\n#..G#.#\n#######", name="pockets")
    d = heatmap_data(plan(maze, gamma=0.9))
    assert d.values[1, 5] == pytest.approx(-20.0, abs=1e-4)
    low, high = value_range(d)
    assert low > 140.0 and high == pytest.approx(199.0)
    ax = plot_value_heatmap(d)
    assert ax.images[0].norm.vmin == low and ax.images[0].norm.vmax == high


def test_shared_colour_limits():
    p = plan(parse_text(MULTI), gamma=0.9)
    ax = plot_value_heatmap(heatmap_data(p), vlim=(-50.0, 250.0))
    assert (ax.images[0].norm.vmin, ax.images[0].norm.vmax) == (-50.0, 250.0)


def test_custom_terrain_is_drawn_and_labelled():
    maze = parse_text("%terrain mud m penalty=-3\n%terrain lava l passable=false\nS.m.\n.l..\n..mG")
    ax = plot_value_heatmap(heatmap_data(plan(maze, gamma=0.9)))
    assert legend_texts(ax)[:2] == ["lava", "mud"]


def big_maze_text(n: int) -> str:
    """An n x n maze: border walls, a wall every 4th row with gaps at alternating ends, bumps and oil."""
    grid = np.full((n, n), ".")
    grid[0, :] = grid[-1, :] = grid[:, 0] = grid[:, -1] = "#"
    for i, r in enumerate(range(4, n - 2, 4)):
        grid[r, 1:-1] = "#"
        grid[r, 1 if i % 2 else n - 2] = "."
    grid[2::8, 5::9] = "b"
    grid[3::8, 7::11] = "o"
    grid[1, 1] = "S"
    grid[n - 2, n - 2] = "G"
    return "\n".join("".join(row) for row in grid)


def test_large_maze_drops_arrows_and_hatches_and_is_quick():
    maze = parse_text(big_maze_text(200), name="big")
    p = plan(maze, RewardPolicy.high_penalty(), Dynamics.deterministic(), gamma=0.999)
    t = time.perf_counter()
    ax = plot_value_heatmap(heatmap_data(p), path=p.path)
    fig = ax.get_figure()
    assert fig is not None
    fig.canvas.draw()
    assert time.perf_counter() - t < 10.0
    assert quivers(ax) == []
    assert not [c for c in ax.collections if isinstance(c, PolyCollection)]  # solid terrain, not hatches
    assert legend_texts(ax)[:3] == ["wall", "speed bump", "oil"]


def test_arrows_can_be_forced_on_large_mazes_and_are_thinned():
    maze = parse_text(big_maze_text(80))
    data = heatmap_data(plan(maze, dynamics=Dynamics.deterministic(), gamma=0.999))
    (q,) = quivers(plot_value_heatmap(data, arrows=True))
    f = arrow_field(data)
    assert f.stride == 2 and f.x.size == q.N
    assert 0 < q.N <= 40 * 40
