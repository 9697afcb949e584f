"""The changes file of ``mazeplan solve --changes``: batches in order, and one clear line per bad input."""

from __future__ import annotations

import pytest

from mazeplan import MazeplanError, parse_text
from mazeplan.formats.changes import load_changes, parse_changes

MAZE = parse_text("S...\n.#..\n...G\n")


def test_batches_in_order_with_comments_and_blank_lines():
    text = "# found an obstacle\n0,2 wall\n 1 , 2  oil \n\n---\n0,2 free  # cleared\n"
    assert parse_changes(text, maze=MAZE) == [{(0, 2): "wall", (1, 2): "oil"}, {(0, 2): "free"}]


def test_a_file_is_read_with_its_line_numbers(tmp_path):
    path = tmp_path / "changes.txt"
    path.write_bytes(b"0,1 wall\r\n---\r\n0,1 lava\r\n")
    with pytest.raises(MazeplanError, match=r"changes.txt, line 3: unknown terrain 'lava'"):
        load_changes(path, MAZE)
    assert load_changes(path) == [{(0, 1): "wall"}, {(0, 1): "lava"}]  # no maze: names are not checked


@pytest.mark.parametrize(("text", "message"), [
    ("0,1 wall\n0;2 wall\n", "<changes>, line 2: expected 'ROW,COL TERRAIN' (e.g. '12,40 wall') or '---', "
                           "got '0;2 wall'"),
    ("0,1\n", "line 1: expected 'ROW,COL TERRAIN'"),
    ("-1,1 wall\n", "line 1: expected 'ROW,COL TERRAIN'"),
    ("---\n0,1 wall\n", "line 1: '---' ends an empty batch of changes"),
    ("0,1 wall\n0,1 oil\n", "line 2: cell (0, 1) is changed twice in one batch"),
    ("# nothing\n\n", "<changes>: no changes"),
    ("5,0 wall\n", "line 1: cell (5, 0) is outside the 3 x 4 grid"),
    ("0,1 free\n---\n2,3 wall\n", "line 3: cell (2, 3) is the goal; replanning keeps the start and the goal"),
    ("0,0 oil\n", "line 1: cell (0, 0) is the start"),
    ("0,1 lava\n", "line 1: unknown terrain 'lava'; known: free, wall, speed_bump, oil"),
])
def test_bad_changes_are_one_clear_line(text, message):
    with pytest.raises(MazeplanError) as err:
        parse_changes(text, maze=MAZE)
    assert message in str(err.value) and "\n" not in str(err.value)


def test_a_missing_file_is_named(tmp_path):
    with pytest.raises(MazeplanError, match="none.txt: no such file"):
        load_changes(tmp_path / "none.txt")


def test_terrain_names_as_a_terrain_line_declares_them_and_standard_input(monkeypatch):
    import io

    assert parse_changes("1,2 ümud\n0,1 9mud\n") == [{(1, 2): "ümud", (0, 1): "9mud"}]
    monkeypatch.setattr("sys.stdin", io.StringIO("\ufeff0,1 wall\n---\n0,1 free\n"))
    assert load_changes("-", MAZE) == [{(0, 1): "wall"}, {(0, 1): "free"}]
    monkeypatch.setattr("sys.stdin", io.StringIO("0,1 lava\n"))
    with pytest.raises(MazeplanError, match=r"^<stdin>, line 1: unknown terrain 'lava'"):
        load_changes("-", MAZE)
