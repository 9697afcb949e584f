"""The readers at the edges of their formats (blank lines before a grid, a terrain option given twice, a byte order
mark in every format and on stdin): say what is meant, ignore nothing silently."""

from __future__ import annotations

import pytest

from mazeplan import parse_text
from mazeplan.errors import FormatError
from mazeplan.formats import load_maze
from mazeplan.formats.json import format_json
from mazeplan.formats.ros import write_ros_map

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
