"""A round robot's footprint (``Maze.inflated``) by Nav2's costmap rules, checked on the vendored public ROS maps
(the TurtleBot3 world, Nav2's depot) against distances computed here from the obstacle cells (a k-d tree) and
against Nav2's inflation formula written out again."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial import cKDTree

from mazeplan import Dynamics, Maze, MazeplanError, RewardPolicy, parse_text
from mazeplan.formats.ros import read_ros_map
from mazeplan.inflation import COST_PREFIX, INSCRIBED, nav2_cost
from mazeplan.planning import plan

ROS = Path(__file__).parent / "data" / "ros"
TB3 = ROS / "turtlebot3_world" / "map.yaml"
DEPOT = ROS / "nav2_depot" / "depot.yaml"
EIGHT = Dynamics(connectivity=8, deterministic_all=True)
SHORTEST = RewardPolicy(step=-1.0, goal=0.0, wall_bump=-1.0)


def clearance_m(maze: Maze, resolution: float, cells) -> np.ndarray:
    """Distance in metres from each cell's centre to the nearest impassable cell's centre, by a k-d tree."""
    tree = cKDTree(np.argwhere(~maze.passable).astype(float))
    return tree.query(np.asarray(cells, dtype=float))[0] * resolution


def walls(grid: np.ndarray, start, goal) -> Maze:
    """A maze of free cells and walls ('#') from a character grid."""
    return Maze((grid == "#").astype(np.int8), start, goal)


def nav2_formula(d: float, r: float, big_r: float, s: float) -> int:
    """costmap_2d's InflationLayer::computeCost, as its source and Nav2's documentation give it."""
    if d == 0:
        return 254
    if d <= r:
        return 253
    if d > big_r:
        return 0
    return int(252 * math.exp(-s * (d - r)))


@pytest.mark.parametrize(("r", "big_r", "s"), [(0.22, 0.55, 10.0), (0.105, 1.0, 3.0), (2.0, 6.0, 0.5)])
def test_inflation_cost_is_nav2s_formula(r, big_r, s):
    rng = np.random.default_rng(0)
    d = np.concatenate([[0.0, r, r + 1e-6, big_r, big_r + 1e-6], rng.uniform(0, 1.3 * big_r, 200)])
    assert nav2_cost(d, r, big_r, s).tolist() == [nav2_formula(x, r, big_r, s) for x in d]


@pytest.fixture(scope="module")
def tb3():
    return read_ros_map(TB3)


def test_the_issues_example_keeps_the_robots_radius(tb3):
    """`solve map.yaml --start-xy -2.0,-0.5 --goal-xy 0.0,1.6 --connectivity 8` passed 0.18 m from a pillar."""
    maze = tb3.maze(start_xy=(-2.0, -0.5), goal_xy=(0.0, 1.6))
    point = plan(maze, SHORTEST, EIGHT, 1.0).path
    assert point.reached and clearance_m(maze, 0.05, point.cells).min() == pytest.approx(0.18, abs=0.005)
    robot = plan(maze.inflated(0.22, frame=tb3.frame), SHORTEST, EIGHT, 1.0).path
    assert robot.reached and clearance_m(maze, 0.05, robot.cells).min() >= 0.22


@pytest.mark.parametrize(("path", "radius", "pairs"), [
    (TB3, 0.22, [((-2.0, -0.5), (0.0, 1.6)), ((-2.0, -0.5), (1.8, 0.5)), ((0.5, -1.8), (-0.5, 1.8))]),
    (TB3, 0.105, [((-1.8, 0.0), (1.8, 0.0))]),
    (DEPOT, 0.3, [((2.0, 2.0), (26.0, 12.0)), ((5.0, 13.0), (28.0, 13.0))]),
])
def test_every_planned_cell_keeps_the_radius_on_public_maps(path, radius, pairs):
    ros = read_ros_map(path)
    for start_xy, goal_xy in pairs:
        maze = ros.maze(start_xy=start_xy, goal_xy=goal_xy)
        for inflation in (None, 3 * radius):
            p = plan(maze.inflated(radius, inflation_radius=inflation, frame=ros.frame), SHORTEST, EIGHT, 1.0).path
            assert p.reached, (start_xy, goal_xy)
            assert clearance_m(maze, ros.frame.resolution, p.cells).min() > radius


def test_inscribed_and_cost_cells_match_an_independent_distance(tb3):
    maze = tb3.maze(start_xy=(-2.0, -0.5), goal_xy=(0.0, 1.6))
    r, big_r, s, k = 0.22, 0.55, 10.0, 2.0
    inflated = maze.inflated(r, inflation_radius=big_r, cost_scaling=s, cost_weight=k, frame=tb3.frame)
    free = np.argwhere(maze.passable)
    d = clearance_m(maze, 0.05, free)
    names = [inflated.terrain_name(tuple(c)) for c in free]
    for (row, col), dist, name in zip(free, d, names):
        want = nav2_formula(dist, r, big_r, s)
        if want == 253:
            assert name == INSCRIBED, (row, col, dist)
        elif want > 0:
            assert name == f"{COST_PREFIX}{want}", (row, col, dist)
            terrain = inflated.legend[inflated.legend.code(name)]
            assert terrain.passable and terrain.penalty == pytest.approx(-k * want / 252)
        else:
            assert name == "free", (row, col, dist)
    assert not inflated.passable[~maze.passable].any()


def test_the_cost_layer_keeps_away_where_it_can_and_still_takes_the_door():
    # two rooms joined by a door 7 cells wide (centre clearance 4 cells), the only way through
    grid = np.full((25, 41), ".")
    grid[12, :] = "#"
    grid[12, 17:24] = "."  # the door
    maze = walls(grid, (2, 20), (22, 20))
    radius = 3.0
    plain = plan(maze.inflated(radius), SHORTEST, EIGHT, 1.0).path
    costly = plan(maze.inflated(radius, inflation_radius=8.0, cost_scaling=0.5, cost_weight=20.0), SHORTEST, EIGHT,
                  1.0).path
    assert plain.reached and costly.reached  # the door (clearance 4 > 3) is the only way
    assert (12, 20) in costly.cells  # through the door's middle
    # away from the door the costly plan keeps farther from the wall than the shortest one needs to
    near = [c for c in costly.cells if abs(c[0] - 12) > 4]
    assert clearance_m(maze, 1.0, near).min() >= clearance_m(maze, 1.0, plain.cells).min()


def test_a_door_narrower_than_the_robot_is_refused_naming_it():
    grid = np.full((15, 30), ".")
    grid[7, :] = "#"
    grid[7, 12:15] = "."  # a door 3 cells wide: its middle (7, 13) is 2 cells from the door posts
    maze = walls(grid, (1, 2), (13, 27))
    plan(maze.inflated(1.9), SHORTEST, EIGHT, 1.0)  # fits
    with pytest.raises(MazeplanError, match=r"cannot reach the goal \(13, 27\): the widest way from the start "
                                            r"passes cell \(7, 1[234]\) only 2 cells from an obstacle.*radius is 2"):
        maze.inflated(2.0)


def test_start_and_goal_are_checked_after_inflation(tb3):
    maze = tb3.maze(start_xy=(-2.0, -0.5), goal_xy=(0.0, 1.6))
    d = clearance_m(maze, 0.05, [maze.goal])[0]
    with pytest.raises(MazeplanError, match=rf"the goal \(152, 200\) at \(0.025, 1.575\) m is {d:.3g} m from an "
                                            r"obstacle; the robot's radius is 0.4 m"):
        maze.inflated(0.4, frame=tb3.frame)


def test_the_map_edge_is_no_obstacle_and_unknown_cells_are(tmp_path):
    open_maze = parse_text("S....\n.....\n....G")
    assert open_maze.inflated(5.0).counts()["inscribed"] == 0  # nothing to inflate: the edge does not
    assert parse_text("S...#\n.....\n....G").inflated(1.0).counts()["inscribed"] == 2
    from PIL import Image

    pixels = np.full((9, 9), 254, dtype=np.uint8)
    pixels[4, 4] = 205  # unknown (occupancy 0.196 is not below free_thresh 0.196)
    Image.fromarray(pixels, "L").save(tmp_path / "u.pgm")
    (tmp_path / "u.yaml").write_text("image: u.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                                     "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    for unknown, inscribed in ((None, 4), ("free", 0)):
        ros = read_ros_map(tmp_path / "u.yaml", unknown=unknown)
        maze = ros.maze((0, 0), (8, 8)).inflated(0.05, frame=ros.frame)
        assert maze.counts()["inscribed"] == inscribed


def test_the_same_plan_from_the_yaml_in_metres_and_from_the_grid_in_cells(tb3):
    maze = tb3.maze(start_xy=(-2.0, -0.5), goal_xy=(1.8, 0.5))
    grid = Maze(np.asarray(maze.terrain), maze.start, maze.goal, maze.legend)
    metres = maze.inflated(0.22, inflation_radius=0.55, cost_scaling=10.0, frame=tb3.frame)
    cells = grid.inflated(0.22 / 0.05, inflation_radius=0.55 / 0.05, cost_scaling=10.0 * 0.05)
    assert np.array_equal(metres.terrain, cells.terrain) and metres.legend == cells.legend
    assert plan(metres, SHORTEST, EIGHT, 1.0).path.cells == plan(cells, SHORTEST, EIGHT, 1.0).path.cells


def test_inflating_twice_and_bad_radii_are_refused():
    maze = parse_text("S.#..\n.....\n....G")
    with pytest.raises(MazeplanError, match="already inflated"):
        maze.inflated(0.5).inflated(0.5)
    for kwargs, what in (({"radius": -1.0}, "radius must be"), ({"radius": 1.0, "inflation_radius": 0.5},
                                                                  "inflation radius must be at least"),
                         ({"radius": 0.5, "cost_scaling": 0.0}, "scaling factor")):
        with pytest.raises(MazeplanError, match=what):
            maze.inflated(**kwargs)


def test_the_gym_env_and_the_tuners_scenario_take_the_inflated_maze():
    from mazeplan.gym import MazeEnv
    from mazeplan.tune.scenario import Design, Scenario, scenario_from_dict

    grid = np.full((9, 14), ".")
    grid[4, 3:11] = "#"
    maze = walls(grid, (0, 0), (8, 13))
    env = MazeEnv(maze, robot_radius=1.5, gamma=1.0)
    assert env.maze == maze.inflated(1.5)
    sc = scenario_from_dict({"robot_radius": 1.5}, maze)
    assert sc.maze == maze.inflated(1.5) and sc.to_dict()["robot_radius"] == 1.5
    assert "robot_radius" not in Scenario(maze).to_dict()  # point-robot digests as before
    design = Design(RewardPolicy(goal=100.0), gamma=0.99)
    policy = sc.plan([design])[0][0].policy
    from mazeplan.rollout import traced_path

    path = traced_path(sc.world(), policy)
    assert path.reached and clearance_m(maze, 1.0, path.cells).min() > 1.5
    with pytest.raises(MazeplanError, match="robot_radius must be"):
        scenario_from_dict({"robot_radius": "wide"}, maze)


def test_heatmaps_show_the_inscribed_ring_and_one_entry_for_the_cost():
    from mazeplan.plot import terrain_styles
    from mazeplan.plot.heatmap import heatmap_data, plot_value_heatmap

    maze = parse_text("S.......\n........\n....#...\n.......G").inflated(1.0, inflation_radius=3.0, cost_scaling=1.0)
    styles = {s.name: s for s in terrain_styles(maze.legend)}
    assert not styles[INSCRIBED].passable and styles[INSCRIBED].color not in {styles["wall"].color}
    costs = [s for n, s in styles.items() if n.startswith(COST_PREFIX)]
    assert len({(s.label, s.color, s.hatch) for s in costs}) == 1 and len(costs) > 1
    ax = plot_value_heatmap(heatmap_data(plan(maze, gamma=0.95)))
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels.count("inflation cost") == 1 and "inscribed (robot radius)" in labels


def test_a_too_wide_robot_on_the_depot_map_is_told_where_it_gets_stuck():
    """Nav2's depot: from (3, 8) m to (27.9, 8.4) m the widest way squeezes to about 1.25 m of clearance."""
    import re

    from scipy import ndimage

    ros = read_ros_map(DEPOT)
    maze = ros.maze(start_xy=(3.0, 8.0), goal_xy=(27.925, 8.425))
    plan(maze.inflated(1.0, frame=ros.frame), SHORTEST, EIGHT, 1.0)  # fits
    with pytest.raises(MazeplanError) as caught:
        maze.inflated(1.3, frame=ros.frame)
    found = re.search(r"passes cell \((\d+), (\d+)\) at \(([-\d.]+), ([-\d.]+)\) m only ([\d.]+) m from an obstacle",
                      str(caught.value))
    assert found, str(caught.value)
    cell = (int(found[1]), int(found[2]))
    assert ros.frame.xy(cell) == pytest.approx((float(found[3]), float(found[4])), abs=0.01)
    free = np.argwhere(maze.passable)
    d = np.zeros(maze.shape)
    d[tuple(free.T)] = clearance_m(maze, ros.frame.resolution, free)
    width = d[cell]
    assert width == pytest.approx(float(found[5]), rel=0.01) and width <= 1.3
    # the named cell is the bottleneck: with it, the start and goal are joined; above its clearance they are not
    for open_cells, joined in ((d >= width - 1e-9, True), (d > width + 1e-9, False)):
        labels = ndimage.label(maze.passable & open_cells)[0]
        assert (labels[maze.start] == labels[maze.goal]) == joined
        if joined:
            assert labels[cell] == labels[maze.start]
