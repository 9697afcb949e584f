"""Path plots: the plotted data by equality, the renderer by smoke tests."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.axes import Axes

from mazeplan import Dynamics, MazeplanError, RewardPolicy, parse_text
from mazeplan.planning import plan
from mazeplan.plot import PathPlotData, path_plot_data, path_xy, plot_path

#: Straight through three speed bumps (4 steps) or round the top lane (8 steps).
TRADE_OFF = """\
#######
#.....#
#.###.#
#SbbbG#
#######
"""


def test_path_xy_swaps_to_column_row():
    assert np.array_equal(path_xy([(1, 2), (1, 3), (2, 3)]), np.array([[2.0, 1.0], [3.0, 1.0], [3.0, 2.0]]))
    assert path_xy([]).shape == (0, 2)
    p = plan(parse_text("S.G"), gamma=1.0)
    assert np.array_equal(path_xy(p.path), np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]))
    with pytest.raises(MazeplanError, match="list of \\(row, col\\) cells"):
        path_xy([(1, 2, 3)])  # type: ignore[list-item]


def test_path_plot_data_of_two_paths():
    maze = parse_text(TRADE_OFF, name="trade")
    low = plan(maze, RewardPolicy.low_penalty(), gamma=0.99).path
    high = plan(maze, RewardPolicy.high_penalty(), gamma=0.99).path
    got = path_plot_data(maze, [low, high], labels=["low", "high"])
    straight = np.array([[c, 3.0] for c in range(1, 6)])
    detour = np.array([[1, 3], [1, 2], [1, 1], [2, 1], [3, 1], [4, 1], [5, 1], [5, 2], [5, 3]], dtype=float)
    assert got == PathPlotData(np.array(maze.terrain), maze.legend, (3, 1), (3, 5), (straight, detour),
                               ("low", "high"), (4, 8), "trade")


def test_default_labels_and_single_inputs():
    maze = parse_text("S.G")
    cells = [(0, 0), (0, 1), (0, 2)]
    assert path_plot_data(maze, cells).labels == ("path",)
    assert path_plot_data(maze, plan(maze, gamma=1.0).path).labels == ("path",)
    assert path_plot_data(maze, [cells, cells[:2]]).labels == ("path 1", "path 2")


def test_bad_paths_are_clear_errors():
    maze = parse_text("S#G\n...")
    with pytest.raises(MazeplanError, match="2 labels for 1 paths"):
        path_plot_data(maze, [(0, 0), (1, 0)], labels=["a", "b"])
    with pytest.raises(MazeplanError, match=r"cell \(2, 0\) is outside the 2 x 3 maze"):
        path_plot_data(maze, [(1, 0), (2, 0)])
    with pytest.raises(MazeplanError, match=r"cell \(0, 1\) is impassable \(wall\)"):
        path_plot_data(maze, [(0, 0), (0, 1)])
    with pytest.raises(MazeplanError, match="no paths"):
        path_plot_data(maze, [])


@pytest.mark.parametrize("connectivity", [4, 8])
def test_plot_path_compares_policies(connectivity):
    maze = parse_text(TRADE_OFF, name="trade")
    dyn = Dynamics(connectivity=connectivity)
    low = plan(maze, RewardPolicy.low_penalty(), dyn, gamma=0.99).path
    high = plan(maze, RewardPolicy.high_penalty(), dyn, gamma=0.99).path
    ax = plot_path(maze, [low, high], labels=["low penalty", "high penalty"])
    assert isinstance(ax, Axes)
    assert ax.get_title() == "trade"
    legend = ax.get_legend()
    assert legend is not None
    assert [t.get_text() for t in legend.get_texts()] == [
        "wall", "speed bump", f"low penalty ({low.steps} steps)", f"high penalty ({high.steps} steps)", "start",
        "goal"]
    lines = [line for line in ax.lines if "penalty" in str(line.get_label())]
    colors = {line.get_color() for line in lines}
    assert len(lines) == 2 and len(colors) == 2


def test_plot_path_on_a_large_maze():
    grid = np.full((120, 150), ".")
    grid[::3, 5::7] = "b"
    grid[0, 0], grid[-1, -1] = "S", "G"
    maze = parse_text("\n".join("".join(r) for r in grid))
    p = plan(maze, dynamics=Dynamics.deterministic(8), gamma=0.999)
    ax = plot_path(maze, p.path, title="")
    assert ax.get_title() == ""
