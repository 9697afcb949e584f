"""A vendored map_server map planned end to end: ``mazeplan solve lab.yaml --start-xy ... --path-out ...``.

The expected path lengths come from a breadth-first search written here over the raw pixels of
``tests/data/ros/lab.pgm`` (drawn with Pillow by ``draw_lab.py``), not from mazeplan.
"""

from __future__ import annotations

import csv
import json
from collections import deque
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from mazeplan.cli import main

LAB = Path(__file__).resolve().parents[1] / "data" / "ros"
START_XY, GOAL_XY = (-1.57, -0.52), (1.52, 0.97)  # pixel (col 8, row 40) and (col 70, row 10)
RES, X0, Y0, ROWS = 0.05, -2.0, -1.0, 50


def bfs_steps(free: np.ndarray, start: tuple[int, int], goal: tuple[int, int]) -> int:
    """Fewest 4-connected moves from start to goal over ``free`` cells."""
    dist = {start: 0}
    todo = deque([start])
    while todo:
        r, c = todo.popleft()
        if (r, c) == goal:
            return dist[(r, c)]
        for nr, nc in ((r - 1, c), (r + 1, c), (r, c - 1), (r, c + 1)):
            if 0 <= nr < free.shape[0] and 0 <= nc < free.shape[1] and free[nr, nc] and (nr, nc) not in dist:
                dist[(nr, nc)] = dist[(r, c)] + 1
                todo.append((nr, nc))
    raise AssertionError("goal not reachable")


def lab_grey() -> np.ndarray:
    """The grey levels of lab.pgm."""
    with Image.open(LAB / "lab.pgm") as img:
        return np.asarray(img)


def lab_free() -> np.ndarray:
    """Free pixels by the trinary rule: occupancy (255 - p) / 255 below 0.196, i.e. grey level 206 and up."""
    return lab_grey() >= 206


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


SHORTEST = ("--deterministic", "--gamma", "1", "--reward-goal", "0", "--evaluation", "exact", "--connectivity", "4")


def test_ros_map_planned_end_to_end(capsys, tmp_path):
    out = tmp_path / "path.csv"
    code, text, err = run(capsys, "solve", LAB / "lab.yaml", f"--start-xy={START_XY[0]},{START_XY[1]}",
                          f"--goal-xy={GOAL_XY[0]},{GOAL_XY[1]}", "--path-out", out,
                          "--terrain-layer", LAB / "lab.terrain.png", "--json", *SHORTEST)
    assert code == 0, err
    report = json.loads(text)
    rows = list(csv.DictReader(out.read_text().splitlines()))
    cells = [(int(r["row"]), int(r["col"])) for r in rows]
    assert cells == [tuple(c) for c in report["path"]]
    assert cells[0] == (40, 8) and cells[-1] == (10, 70)
    free = lab_free()
    assert all(free[c] for c in cells)  # never through a wall, unknown space or the faint marks
    assert all(abs(a[0] - b[0]) + abs(a[1] - b[1]) == 1 for a, b in zip(cells, cells[1:]))
    assert len(cells) - 1 == bfs_steps(free, (40, 8), (10, 70))  # 92: the doorway is on the way
    assert report["terrain_hits"] == {"speed_bump": 2}  # the 2-pixel bump spans the right room
    for r in rows:  # cell centres in metres: x = x0 + (col + 0.5) res, y = y0 + (rows - row - 0.5) res
        assert float(r["x"]) == pytest.approx(X0 + (int(r["col"]) + 0.5) * RES)
        assert float(r["y"]) == pytest.approx(Y0 + (ROWS - int(r["row"]) - 0.5) * RES)


def test_unknown_space_can_be_made_passable(capsys, tmp_path):
    # with unknown cells free, the unscanned patch and the faint marks open, but not the outside: it is walled
    free = lab_grey() >= 150
    start, goal = (40, 8), (15, 60)  # the goal inside the unscanned patch
    code, text, err = run(capsys, "solve", LAB / "lab.yaml", f"--start-xy={START_XY[0]},{START_XY[1]}",
                          "--goal", "15,60", "--unknown", "free", "--json", *SHORTEST)
    assert code == 0, err
    assert json.loads(text)["path_steps"] == bfs_steps(free, start, goal)


def test_downsampled_plan(capsys, tmp_path):
    # cells of 0.1 m: 2 x 2 pixels from the lower-left corner; a cell is free when all its pixels are
    free = lab_free()[::-1]  # row 0 = bottom
    coarse = free.reshape(25, 2, 40, 2).all(axis=(1, 3))[::-1]
    start, goal = (20, 4), (5, 35)  # pixel (col 8, row 40) is 9 rows up: coarse row 24 - 4; (70, 10): 24 - 19
    out = tmp_path / "path.json"
    code, text, err = run(capsys, "solve", LAB / "lab.yaml", "--start-xy", f"{START_XY[0]},{START_XY[1]}",
                          "--goal-xy", f"{GOAL_XY[0]},{GOAL_XY[1]}", "--cell-size", "0.1", "--path-out", out,
                          "--json", *SHORTEST)
    assert code == 0, err
    report = json.loads(text)
    assert report["path"][0] == list(start) and report["path"][-1] == list(goal)
    assert report["path_steps"] == bfs_steps(coarse, start, goal)
    msg = json.loads(out.read_text())
    first = msg["poses"][0]["pose"]["position"]
    assert (first["x"], first["y"]) == pytest.approx((X0 + 4.5 * 0.1, Y0 + (25 - 20 - 0.5) * 0.1))


def test_nav_path_matches_the_ros2_message_definition(tmp_path, capsys):
    from rosbags.typesys import Stores, get_typestore

    out = tmp_path / "path.yaml"
    code, _, err = run(capsys, "solve", LAB / "lab.yaml", f"--start-xy={START_XY[0]},{START_XY[1]}",
                       f"--goal-xy={GOAL_XY[0]},{GOAL_XY[1]}", "--path-out", out, *SHORTEST)
    assert code == 0, err
    import yaml

    doc = yaml.safe_load(out.read_text())
    store = get_typestore(Stores.ROS2_HUMBLE)

    def build(value, typename):
        _, fields = store.fielddefs[typename]
        assert set(value) == {name for name, _ in fields}, typename
        kwargs = {}
        for name, (kind, spec) in fields:
            if kind.name == "NAME":
                kwargs[name] = build(value[name], spec)
            elif kind.name == "SEQUENCE":
                kwargs[name] = [build(v, spec[0][1]) for v in value[name]]
            else:
                assert isinstance(value[name], int if "int" in spec[0] else float if "float" in spec[0] else str)
                kwargs[name] = value[name]
        return store.types[typename](**kwargs)

    msg = build(doc, "nav_msgs/msg/Path")
    back = store.deserialize_cdr(store.serialize_cdr(msg, "nav_msgs/msg/Path"), "nav_msgs/msg/Path")
    assert back.header.frame_id == "map" and len(back.poses) == bfs_steps(lab_free(), (40, 8), (10, 70)) + 1
    q = back.poses[0].pose.orientation
    assert q.x ** 2 + q.y ** 2 + q.z ** 2 + q.w ** 2 == pytest.approx(1.0)
    first, second = back.poses[0].pose.position, back.poses[1].pose.position
    heading = 2 * np.arctan2(q.z, q.w)
    assert np.arctan2(second.y - first.y, second.x - first.x) == pytest.approx(heading)


@pytest.mark.parametrize(("args", "message"), [
    (["--start-xy=9,9", "--goal-xy=1.52,0.97"], "start: the point (9, 9) m is outside the map"),
    (["--start-xy=-1.9,-0.9", "--goal-xy=1.52,0.97"], "start (-1.9, -0.9) m is in cell (48, 2), which is wall"),
    (["--goal-xy=1.52,0.97"], "a ROS map has no start; give --start-xy X,Y"),
    (["--start-xy=-1.57,-0.52", "--start", "40,8", "--goal-xy=1.52,0.97"], "not both"),
    (["--start-xy=-1.57,-0.52", "--goal-xy=1.52,0.97", "--cell-size", "0.07"], "not a whole multiple"),
    (["--start-xy=-1.57,-0.52", "--goal-xy=1.52,0.97", "--unknown", "lava"], "unknown terrain 'lava'"),
    (["--start-xy=-1.57,-0.52", "--goal-xy=1.52,0.97", "--terrain-color", "oil=nocolour"], "is not a colour"),
    (["--start-xy=-1.57,-0.52", "--goal-xy=1.52,0.97", "--terrain-layer", "missing.png"], "no such image"),
    (["--start-xy=-1.57,-0.52", "--goal-xy=1.52,0.97", "--path-out", "p.txt"], "expected a .csv, .json or .yaml"),
])
def test_bad_input_is_one_line_and_writes_nothing(capsys, tmp_path, monkeypatch, args, message):
    monkeypatch.chdir(tmp_path)
    extra = [] if "--path-out" in args else ["--path-out", "never.csv"]
    code, out, err = run(capsys, "solve", LAB / "lab.yaml", *args, *extra, *SHORTEST)
    assert code == 2 and out == ""
    assert err.startswith("mazeplan: error: ") and err.count("\n") == 1 and message in err, err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(("yaml_text", "message"), [
    ("image: lab.pgm\nresolution: 0.05\n", "missing 'origin', 'negate', 'occupied_thresh', 'free_thresh'"),
    ("image: lab.pgm\nresolution: [0.05\n", "line 2"),
    ("image: lab.pgm\nresolution: 0.05\norigin: [0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.2\n",
     "'origin' must be [x, y, yaw]"),
    ("image: lab.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.2\nfree_thresh: 0.6\n",
     "0 <= free_thresh <= occupied_thresh <= 1"),
    ("image: lab.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.2\n"
     "mode: fuzzy\n", "'mode' must be trinary, scale or raw"),
    ("image: nowhere.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.2\n",
     "nowhere.pgm: no such image file"),
    ("image: lab.yaml\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.2\n",
     "not a readable image"),
])
def test_bad_map_files(capsys, tmp_path, yaml_text, message):
    (tmp_path / "lab.pgm").write_bytes((LAB / "lab.pgm").read_bytes())
    (tmp_path / "lab.yaml").write_text(yaml_text)
    code, out, err = run(capsys, "solve", tmp_path / "lab.yaml", "--start", "40,8", "--goal", "10,70")
    assert code == 2 and message in err and err.count("\n") == 1, err


def test_metres_need_a_ros_map(capsys, tmp_path):
    maze = tmp_path / "m.txt"
    maze.write_text("S.G\n")
    code, _, err = run(capsys, "solve", maze, "--start-xy=0.5,0.5")
    assert code == 2 and "--start-xy needs a ROS map (.yaml)" in err


def test_path_out_for_a_text_maze_uses_one_metre_cells(capsys, tmp_path):
    maze = tmp_path / "m.txt"
    maze.write_text("S..\n..G\n")
    code, _, err = run(capsys, "solve", maze, "--path-out", tmp_path / "p.csv", "--deterministic")
    assert code == 0, err
    rows = list(csv.DictReader((tmp_path / "p.csv").read_text().splitlines()))
    assert (rows[0]["x"], rows[0]["y"], rows[-1]["x"], rows[-1]["y"]) == ("0.5", "1.5", "2.5", "0.5")


def test_generate_writes_a_ros_map(capsys, tmp_path):
    code, _, err = run(capsys, "generate", "multi-modal", "--rows", "12", "--cols", "12", "-o", tmp_path / "g.yaml")
    assert code == 0, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["g.pgm", "g.terrain.png", "g.yaml"]
    code, out, err = run(capsys, "show", tmp_path / "g.yaml")
    assert code == 0 and out.count("\n") == 12 and "S" in out and "G" in out
