"""Issue 20 section 5, the readers: say what is meant, ignore nothing silently."""

from __future__ import annotations

import json

import pytest

from mazeplan import parse_text
from mazeplan.errors import FormatError
from mazeplan.formats import load_maze
from mazeplan.formats.json import format_json
from mazeplan.formats.ros import read_ros_map, write_ros_map
from mazeplan.formats.ros.metadata import parse_map_yaml

BOM = "\ufeff"
MAZE = "#####\n#S.G#\n#####\n"


def test_blank_lines_before_the_grid_are_skipped_like_those_after_it():
    """Old message: 'row has 5 cells, expected 0 like the first row'."""
    assert parse_text("\n\n" + MAZE + "\n") == parse_text(MAZE)
    assert parse_text("%terrain mud m penalty=-3\n\nSmG\n").shape == (1, 3)


def test_a_terrain_option_given_twice_is_refused_not_taken_last():
    with pytest.raises(FormatError, match=r"line 1: penalty= is given twice"):
        parse_text("%terrain mud m penalty=-1 penalty=-3\nSmG\n")


@pytest.mark.parametrize("suffix", [".txt", ".json", ".yaml"])
def test_a_byte_order_mark_is_read_in_every_format(tmp_path, suffix):
    """Windows editors write a BOM; the JSON and YAML parsers refused it (only .txt worked)."""
    maze = parse_text(MAZE)
    plain = tmp_path / f"plain{suffix}"
    if suffix == ".yaml":
        write_ros_map(maze, plain)
    else:
        plain.write_text(format_json(maze) if suffix == ".json" else MAZE)
    marked = tmp_path / f"marked{suffix}"
    marked.write_bytes(BOM.encode() + plain.read_bytes())
    if suffix == ".yaml":
        marked.with_suffix(".pgm").write_bytes(plain.with_suffix(".pgm").read_bytes())
        marked.write_text(marked.read_text(encoding="utf-8").replace("plain.pgm", "marked.pgm"), encoding="utf-8")
    assert (load_maze(marked).terrain == load_maze(plain).terrain).all()


def test_a_byte_order_mark_on_stdin_json_is_read_as_json(monkeypatch):
    """It was taken for mazeplan text ('unknown cell '{''): the BOM hid the '{'."""
    import io

    monkeypatch.setattr("sys.stdin", io.StringIO(BOM + format_json(parse_text(MAZE))))
    assert load_maze("-").goal == (1, 3)


def test_a_scen_file_with_a_byte_order_mark(tmp_path):
    (tmp_path / "s.map").write_text("type octile\nheight 3\nwidth 5\nmap\n@@@@@\n@...@\n@@@@@\n")
    (tmp_path / "s.scen").write_text(BOM + "version 1\n0\ts.map\t5\t3\t1\t1\t3\t1\t2\n", encoding="utf-8")
    assert load_maze(tmp_path / "s.map", scen=tmp_path / "s.scen").goal == (1, 3)


YAML = ("image: m.pgm\nresolution: {res}\norigin: [{x}, -1.5e+0, 0]\nnegate: 0\noccupied_thresh: 6.5e-1\n"
        "free_thresh: 0.196\n")


@pytest.mark.parametrize(("res", "x", "expect"), [("5e-2", "-2e0", (0.05, -2.0)), ("1E-1", "3.5E1", (0.1, 35.0)),
                                                  ("0.05", "-2", (0.05, -2.0))])
def test_ros_yaml_numbers_in_exponent_form_are_numbers(res, x, expect):
    """ROS reads map YAML with yaml-cpp, whose numbers are YAML 1.2's: 5e-2 is 0.05 (PyYAML's YAML 1.1
    wants '5.0e-2' and read '5e-2' as a string, so the map was refused)."""
    meta, _ = parse_map_yaml(YAML.format(res=res, x=x))
    assert (meta.resolution, meta.origin[0]) == pytest.approx(expect)
    assert meta.origin[1] == -1.5 and meta.occupied_thresh == 0.65


def test_ros_yaml_strings_that_look_like_numbers_stay_strings(tmp_path):
    """Only plain scalars in exponent form change: a quoted '5e-2' is still refused as a resolution."""
    with pytest.raises(FormatError, match="'resolution' must be a finite number, got '5e-2'"):
        parse_map_yaml(YAML.format(res="'5e-2'", x="0"))


def test_round_trip_through_a_written_ros_map_still_holds(tmp_path):
    maze = parse_text(MAZE)
    path = write_ros_map(maze, tmp_path / "m.yaml", resolution=5e-2)
    assert json.loads(json.dumps(read_ros_map(path).frame.resolution)) == 0.05
