"""mazeplan text, JSON and Moving AI formats: round trips and clear errors."""

from __future__ import annotations

import numpy as np
import pytest

from mazeplan import FormatError, MazeplanError, format_text, load_maze, parse_text, save_maze
from mazeplan.formats.movingai import parse_map, parse_scen

CUSTOM = ("%terrain mud m passable=true penalty=-3 slip=0.1\n"
          "%terrain lava L passable=false penalty=0 slip=0\nS.m#\nLob.\n...G\n")


def test_text_round_trip_is_byte_exact():
    for text in ("S.b\n#oG\n", CUSTOM):
        assert format_text(parse_text(text)) == text


def test_custom_terrain_is_declared():
    maze = parse_text(CUSTOM)
    mud = maze.legend[maze.legend.code("mud")]
    assert (mud.penalty, mud.slip, mud.passable) == (-3.0, 0.1, True)
    assert not maze.legend[maze.legend.code("lava")].passable
    assert maze.terrain_name((1, 0)) == "lava"


@pytest.mark.parametrize("suffix", [".txt", ".json"])
def test_save_load_round_trip(tmp_path, suffix):
    maze = parse_text(CUSTOM)
    path = tmp_path / f"m{suffix}"
    save_maze(maze, path)
    assert load_maze(path) == maze


@pytest.mark.parametrize(("text", "message"), [
    ("S.\n.G.\n", "line 2: row has 3 cells, expected 2"),
    ("S.x\n..G\n", "line 1: unknown cell 'x' at column 2"),
    ("...\n..G\n", "no start S"),
    ("S..\n...\n", "no goal G"),
    ("S.S\n..G\n", "line 1: a second start"),
    ("%terrain mud\nS.G\n", "line 1: expected '%terrain NAME SYMBOL"),
    ("%terrain mud b\nS.G\n", "symbol 'b' is used by both"),
    ("%terrain mud m slip=2\nS.G\n", "line 1: terrain 'mud': slip must be in [0, 1]"),
    ("%color red\nS.G\n", "line 1: header lines must start with '%terrain '"),
    ("", "no grid rows"),
])
def test_text_errors_name_the_line(text, message):
    with pytest.raises(FormatError, match="maze.txt") as err:
        parse_text(text, source="maze.txt")
    assert message in str(err.value)


def test_start_on_a_wall_is_refused():
    with pytest.raises(MazeplanError, match=r"start \(0, 0\) is on impassable terrain 'wall'"):
        parse_text("#.G\nS..\n").with_endpoints(start=(0, 0))


def test_movingai_map_and_scen(movingai_dir):
    grid = parse_map((movingai_dir / "maps/dao/arena.map").read_text())
    assert grid.shape == (49, 49)
    problems = parse_scen((movingai_dir / "scenarios/dao/arena.map.scen").read_text())
    assert len(problems) == 160 and problems[0].bucket == 0


@pytest.mark.parametrize(("text", "message"), [
    ("type octile\nheight 2\nwidth 2\nmap\n..\n", "expected 2 grid rows, found 1"),
    ("type octile\nheight 1\nwidth 2\nmap\n.X\n", "line 5: unknown map character 'X'"),
    ("type octile\nheight x\nwidth 2\nmap\n..\n", "integer 'height' and 'width'"),
    ("colour red\n", "line 1: expected 'type', 'height', 'width' or 'map'"),
])
def test_map_errors(text, message):
    with pytest.raises(FormatError, match="a.map") as err:
        parse_map(text, "a.map")
    assert message in str(err.value)


def test_scen_errors():
    with pytest.raises(FormatError, match="line 1"):
        parse_scen("1\tx\n", "a.scen")
    with pytest.raises(FormatError, match="line 2: expected 9 fields"):
        parse_scen("version 1\n0\tmap\t1\n", "a.scen")


def test_load_errors(tmp_path, movingai_dir):
    with pytest.raises(MazeplanError, match="no such file"):
        load_maze(tmp_path / "missing.txt")
    with pytest.raises(MazeplanError, match="give --scen FILE or --start and --goal"):
        load_maze(movingai_dir / "maps/dao/arena.map")
    with pytest.raises(MazeplanError, match="scenario index 999 out of range"):
        load_maze(movingai_dir / "maps/dao/arena.map", scen=movingai_dir / "scenarios/dao/arena.map.scen",
                  scen_index=999)
    (tmp_path / "bin.txt").write_bytes(b"\xff\xfe\x00")
    with pytest.raises(FormatError, match="not a UTF-8 text file"):
        load_maze(tmp_path / "bin.txt")


def test_movingai_orientation(movingai_dir):
    maze = load_maze(movingai_dir / "maps/dao/arena.map", scen=movingai_dir / "scenarios/dao/arena.map.scen")
    # first problem line: start x=1 y=11, goal x=1 y=12 -> (row, col) = (y, x)
    assert maze.start == (11, 1) and maze.goal == (12, 1)
    assert maze.passable[maze.start] and np.count_nonzero(maze.passable) > 0
