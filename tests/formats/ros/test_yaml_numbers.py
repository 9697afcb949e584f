"""Numbers in a ROS map's YAML as ROS reads them (YAML 1.2, exponent form included), and through a written map."""

from __future__ import annotations

import json

import pytest

from mazeplan import parse_text
from mazeplan.errors import FormatError
from mazeplan.formats.ros import read_ros_map, write_ros_map
from mazeplan.formats.ros.metadata import parse_map_yaml

MAZE = "#####\n#S.G#\n#####\n"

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
