"""``--robot-radius`` and the inflation options of ``solve`` and ``show`` on the vendored TurtleBot3 world map
(ROBOTIS, Apache-2.0): clearances checked by a k-d tree over the map's obstacle pixels, read here with Pillow."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from scipy.spatial import cKDTree

from mazeplan import Maze, save_maze
from mazeplan.cli import main
from mazeplan.formats.ros import write_ros_map

TB3 = Path(__file__).resolve().parents[1] / "data" / "ros" / "turtlebot3_world"
RES, X0, Y0 = 0.05, -10.0, -10.0
EXAMPLE = ("--start-xy", "-2.0,-0.5", "--goal-xy", "0.0,1.6")
SHORTEST = ("--deterministic", "--gamma", "1", "--reward-goal", "0")


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def tb3_free() -> np.ndarray:
    """Free pixels by the trinary rule (occupancy (255 - p) / 255 below 0.196: grey 206 and up); the rest,
    occupied or unknown, are obstacles."""
    with Image.open(TB3 / "map.pgm") as img:
        return np.asarray(img) >= 206


def clearance(cells) -> np.ndarray:
    """Metres from each cell's centre to the nearest obstacle pixel's centre."""
    tree = cKDTree(np.argwhere(~tb3_free()).astype(float))
    return tree.query(np.asarray(cells, dtype=float))[0] * RES


def test_the_issues_example_keeps_the_radius_and_is_8_connected(capsys, tmp_path):
    code, text, err = run(capsys, "solve", TB3 / "map.yaml", *EXAMPLE, "--json", *SHORTEST)
    assert code == 0, err
    point = json.loads(text)
    assert point["connectivity"] == 8  # the default on a ROS map
    assert clearance(point["path"]).min() == pytest.approx(0.18, abs=0.005)
    for extra in ((), ("--inflation-radius", "0.55")):
        code, text, err = run(capsys, "solve", TB3 / "map.yaml", *EXAMPLE, "--robot-radius", "0.22", "--json",
                              *SHORTEST, *extra)
        assert code == 0, err
        robot = json.loads(text)
        assert robot["reached_goal"] and clearance(robot["path"]).min() >= 0.22
        assert robot["robot_radius"] == 0.22
    code, text, err = run(capsys, "solve", TB3 / "map.yaml", *EXAMPLE, "--robot-radius", "0.22", *SHORTEST)
    assert "robot radius 0.22 m:" in text and "8-connected (the default for ROS maps" in text


def test_path_out_poses_face_the_next_segment(capsys, tmp_path):
    out = tmp_path / "path.csv"
    code, _, err = run(capsys, "solve", TB3 / "map.yaml", *EXAMPLE, "--robot-radius", "0.22", "--inflation-radius",
                       "0.55", "--path-out", out, *SHORTEST)
    assert code == 0, err
    rows = list(csv.DictReader(out.read_text().splitlines()))
    xy = [(float(r["x"]), float(r["y"])) for r in rows]
    for k in range(len(rows) - 1):
        want = math.atan2(xy[k + 1][1] - xy[k][1], xy[k + 1][0] - xy[k][0])
        assert float(rows[k]["yaw"]) == pytest.approx(want)
    assert float(rows[-1]["yaw"]) == pytest.approx(float(rows[-2]["yaw"]))
    assert any(abs(float(r["yaw"])) % (math.pi / 2) > 0.1 for r in rows)  # diagonal moves


def test_the_same_plan_from_the_yaml_in_metres_and_from_the_grid_in_cells(capsys, tmp_path):
    code, text, err = run(capsys, "solve", TB3 / "map.yaml", *EXAMPLE, "--robot-radius", "0.22",
                          "--inflation-radius", "0.55", "--json", *SHORTEST)
    assert code == 0, err
    metres = json.loads(text)
    grid = tmp_path / "grid.json"
    free = tb3_free()
    save_maze(Maze((~free).astype(np.int8), tuple(metres["start"]), tuple(metres["goal"])), grid)
    code, text, err = run(capsys, "solve", grid, "--robot-radius", str(0.22 / RES), "--inflation-radius",
                          str(0.55 / RES), "--cost-scaling", str(10.0 * RES), "--connectivity", "8", "--json",
                          *SHORTEST)
    assert code == 0, err
    assert json.loads(text)["path"] == metres["path"]


def test_a_door_narrower_than_the_robot_is_refused_naming_it(capsys, tmp_path):
    grid = np.zeros((40, 60), dtype=np.int8)
    grid[20, :] = 1
    grid[20, 30:35] = 0  # a door 5 cells (0.25 m) wide: its middle, (20, 32), is 0.15 m from the posts
    yaml = write_ros_map(Maze(grid, (5, 5), (35, 55)), tmp_path / "doors.yaml", resolution=0.05)
    assert run(capsys, "solve", yaml, "--robot-radius", "0.14", *SHORTEST)[0] == 0
    code, text, err = run(capsys, "solve", yaml, "--robot-radius", "0.2", *SHORTEST)
    assert code == 2 and text == ""
    assert err.startswith("mazeplan: error: ") and err.count("\n") == 1
    assert "the robot cannot reach the goal (35, 55): the widest way from the start passes cell (20, 32) at " \
           "(1.625, 0.975) m only 0.15 m from an obstacle" in err and "the robot's radius is 0.2 m" in err


def test_start_too_close_and_options_without_a_radius_are_refused(capsys):
    code, _, err = run(capsys, "solve", TB3 / "map.yaml", *EXAMPLE, "--robot-radius", "0.4")
    assert code == 2 and "m from an obstacle; the robot's radius is 0.4 m" in err
    code, _, err = run(capsys, "solve", TB3 / "map.yaml", *EXAMPLE, "--inflation-radius", "0.55")
    assert code == 2 and "--inflation-radius needs --robot-radius" in err


def test_show_draws_the_inflated_maze(capsys, tmp_path):
    maze = tmp_path / "m.txt"
    maze.write_text("S.......\n........\n....#...\n.......G\n")
    code, text, err = run(capsys, "show", maze, "--robot-radius", "1", "--inflation-radius", "3", "--cost-scaling",
                          "1", "--path")
    assert code == 0, err
    lines = text.splitlines()
    assert lines[2][3:6] == "~#~" and lines[-1].startswith("legend: ~ inscribed, ")
    assert "inflation cost 34..166 (5 levels)" in lines[-1]
