"""Hypothesis fuzzing of the map parsers: mazeplan text, Moving AI .map and .scen, JSON.

Any input either parses (and then round-trips) or raises mazeplan's own error naming the file,
and the line when there is one; never another exception, never a hang (each call runs under a
5-second alarm). ``MAZEPLAN_FUZZ_EXAMPLES`` scales the number of examples per test (default 150).
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from hangs import alarm
from mazeplan import FormatError, MazeplanError, format_text, load_maze, parse_text
from mazeplan.formats.json import format_json, parse_json
from mazeplan.formats.movingai import parse_map, parse_scen, read_scen

EXAMPLES = int(os.environ.get("MAZEPLAN_FUZZ_EXAMPLES", "150"))
FUZZ = settings(max_examples=EXAMPLES, deadline=None, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
SOURCE = "fuzzed.input"
SECONDS = 5

VALID_TEXT = [
    "S.#\n.oG\n",
    "#######\n#S.b..#\n#.##o.#\n#...bG#\n#######\n",
    "%terrain mud m passable=true penalty=-3 slip=0.1\n%terrain lava L passable=false\nS.m#\nLob.\n...G\n",
]
VALID_MAP = [
    "type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\nT..S\n",
    "type octile\nheight 2\nwidth 2\nmap\n.G\nWO\n",
]
VALID_SCEN = [
    "version 1\n0\tm.map\t4\t3\t0\t0\t3\t2\t3.82842712\n1\tm.map\t4\t3\t1\t0\t0\t2\t2.41421356\n",
    "version 1.0\n0 m.map 4 3 0 0 3 2 3.5\n",
]
VALID_JSON = [
    '{"rows": ["S.#", ".oG"]}',
    '{"name": "m", "rows": ["..m", "#.."], "start": [0, 0], "goal": [1, 2],'
    ' "terrain": [{"name": "mud", "symbol": "m", "passable": true, "penalty": -3.0, "slip": 0.1}]}',
]
#: Characters the formats give meaning to, mixed into random text so that it gets past the first checks.
SPECIAL = "SG.#bo%@OTWm \t\n\r=-+.0123456789eEinf nan{}[]\":,terrain passable penalty slip true false " \
          "type octile height width map version\x00\x0b\x0c\x1c\x85\u2028\ufeff\u00e9\U0001f600"


def editor_lines(text: str) -> int:
    """Lines an editor shows: split at \\n, \\r\\n and \\r only."""
    return text.replace("\r\n", "\n").replace("\r", "\n").count("\n") + 1


def attempt(parse: Callable[..., Any], text: str, *args: Any, source: str = SOURCE, lines: int | None = None) -> Any:
    """Parse; return the result, or None after checking the error is mazeplan's own and says where
    (``lines``: how many lines the input has, when ``text`` is not the input itself)."""
    lines = editor_lines(text) if lines is None else lines
    try:
        with alarm(SECONDS):
            result = parse(text, *args)
        event("parsed")
        return result
    except FormatError as err:
        event("FormatError " + ("with line" if err.line is not None else "whole file"))
        assert err.source == source, err
        assert str(err).startswith(source), err
        if err.line is not None:
            assert 1 <= err.line <= lines, (err.line, lines, err)
        assert "\n" not in str(err), f"error message is not one line: {err!r}"
    except MazeplanError as err:
        event("MazeplanError")
        assert source in str(err), f"error does not name the file: {err}"
        assert "\n" not in str(err), f"error message is not one line: {err!r}"
    return None


texts = st.text(alphabet=st.sampled_from(SPECIAL), max_size=200) | st.text(max_size=120)


@st.composite
def mutated(draw: st.DrawFn, samples: list[str]) -> str:
    """A valid sample with a few random edits: insert, delete, replace, duplicate or swap lines, truncate."""
    text = draw(st.sampled_from(samples))
    for _ in range(draw(st.integers(1, 4))):
        kind = draw(st.sampled_from(["insert", "delete", "replace", "dup_line", "swap_lines", "truncate"]))
        i = draw(st.integers(0, len(text)))
        if kind == "insert":
            text = text[:i] + draw(st.text(alphabet=st.sampled_from(SPECIAL), min_size=1, max_size=6)) + text[i:]
        elif kind == "delete":
            text = text[:i] + text[i + draw(st.integers(1, 5)):]
        elif kind == "replace" and i < len(text):
            text = text[:i] + draw(st.sampled_from(SPECIAL)) + text[i + 1:]
        elif kind in ("dup_line", "swap_lines"):
            lines = text.split("\n")
            j, k = draw(st.integers(0, len(lines) - 1)), draw(st.integers(0, len(lines) - 1))
            if kind == "dup_line":
                lines.insert(j, lines[k])
            else:
                lines[j], lines[k] = lines[k], lines[j]
            text = "\n".join(lines)
        elif kind == "truncate":
            text = text[:i]
    return text


# --- mazeplan text ------------------------------------------------------------------------------


def check_text(text: str) -> None:
    maze = attempt(parse_text, text, SOURCE)
    if maze is not None:  # what parses, round-trips
        again = parse_text(format_text(maze), SOURCE)
        assert again == maze and again.legend == maze.legend


@FUZZ
@given(texts)
def test_fuzz_text_random(text: str) -> None:
    check_text(text)


@FUZZ
@given(mutated(VALID_TEXT))
def test_fuzz_text_mutated(text: str) -> None:
    check_text(text)


# --- Moving AI .map and .scen -------------------------------------------------------------------


def check_map(text: str) -> None:
    grid = attempt(parse_map, text, SOURCE)
    if grid is not None:
        assert grid.ndim == 2 and grid.size > 0


def check_scen(text: str) -> None:
    problems = attempt(parse_scen, text, SOURCE)
    if problems is not None:
        assert all(p.width > 0 and p.height > 0 and p.optimal_length >= 0 for p in problems)


@FUZZ
@given(texts)
def test_fuzz_map_random(text: str) -> None:
    check_map(text)


@FUZZ
@given(mutated(VALID_MAP))
def test_fuzz_map_mutated(text: str) -> None:
    check_map(text)


@FUZZ
@given(texts)
def test_fuzz_scen_random(text: str) -> None:
    check_scen(text)


@FUZZ
@given(mutated(VALID_SCEN))
def test_fuzz_scen_mutated(text: str) -> None:
    check_scen(text)


# --- JSON ---------------------------------------------------------------------------------------


def check_json(text: str) -> None:
    maze = attempt(parse_json, text, SOURCE)
    if maze is not None:
        assert parse_json(format_json(maze), SOURCE) == maze


json_values = st.recursive(
    st.none() | st.booleans() | st.integers(-5, 30) | st.floats(allow_nan=True) | st.text(SPECIAL, max_size=8),
    lambda inner: st.lists(inner, max_size=5) | st.dictionaries(st.text(SPECIAL, max_size=6), inner, max_size=4),
    max_leaves=12,
)
@st.composite
def grid_rows(draw: st.DrawFn) -> list[str]:
    """Rows of one width with one S and one G somewhere (often a valid maze)."""
    h, w = draw(st.integers(1, 5)), draw(st.integers(1, 6))
    cells = [draw(st.sampled_from(".....#bom")) for _ in range(h * w)]
    for ch in "SG":
        cells[draw(st.integers(0, h * w - 1))] = ch
    return ["".join(cells[r * w:(r + 1) * w]) for r in range(h)]


rows = grid_rows() | st.lists(st.text(alphabet=st.sampled_from("SG.#bom@ \u00e9"), max_size=6), max_size=5)
cell = st.lists(st.integers(-2, 8), min_size=2, max_size=2) | st.lists(
    st.integers(-2, 8) | st.floats() | st.booleans() | st.text(max_size=2), max_size=3)
terrain_entry = st.fixed_dictionaries({}, optional={
    "name": st.sampled_from(["mud", "free", "wall", "x y", ""]) | json_values,
    "symbol": st.sampled_from(["m", "#", "S", "%", "mm", " "]) | json_values,
    "passable": st.booleans() | json_values,
    "penalty": st.floats() | json_values,
    "slip": st.floats(-1, 2) | json_values,
    "colour": json_values,
})
maze_objects = st.fixed_dictionaries({}, optional={
    "rows": rows | rows | json_values, "start": cell | json_values, "goal": cell | json_values,
    "terrain": st.lists(terrain_entry, max_size=3) | st.just([{"name": "mud", "symbol": "m", "penalty": -2}])
    | json_values, "name": st.text(max_size=5) | json_values,
})


@FUZZ
@given(texts)
def test_fuzz_json_random(text: str) -> None:
    check_json(text)


@FUZZ
@given(mutated(VALID_JSON))
def test_fuzz_json_mutated(text: str) -> None:
    check_json(text)


MUD = [{"name": "mud", "symbol": "m", "penalty": -2}]
likely_mazes = st.fixed_dictionaries({"rows": grid_rows()}, optional={
    "name": st.text(max_size=5), "terrain": st.just(MUD) | terrain_entry.map(lambda t: [t]),
    "start": cell, "goal": cell})


@FUZZ
@given(likely_mazes | maze_objects | json_values)
def test_fuzz_json_structured(data: Any) -> None:
    check_json(json.dumps(data))


def test_deeply_nested_json_is_a_format_error() -> None:
    with pytest.raises(FormatError, match="fuzzed.input"):
        parse_json("[" * 100_000 + "]" * 100_000, SOURCE)


def test_overlong_numbers_are_format_errors() -> None:
    for parse, text in ((parse_json, '{"rows": ["SG"], "name": ' + "9" * 5000 + "}"),
                        (parse_scen, "version 1\n" + "9" * 5000 + " m.map 1 1 0 0 0 0 1\n"),
                        (parse_map, "type octile\nheight " + "9" * 5000 + "\nwidth 1\nmap\n.\n")):
        with pytest.raises(FormatError, match="fuzzed.input"):
            parse(text, SOURCE)


def test_a_huge_declared_width_allocates_nothing() -> None:
    with alarm(SECONDS), pytest.raises(FormatError, match="line 5: row has 1 cells, expected 1000000000000"):
        parse_map("type octile\nheight 1\nwidth 1000000000000\nmap\n.\n", SOURCE)


# --- whole files: random bytes through load_maze and read_scen ----------------------------------


@FUZZ
@given(data=st.binary(max_size=300) | mutated(VALID_TEXT + VALID_MAP + VALID_JSON).map(str.encode),
       suffix=st.sampled_from([".txt", ".map", ".json", ".scen"]))
def test_fuzz_files_of_random_bytes(tmp_path_factory: pytest.TempPathFactory, data: bytes, suffix: str) -> None:
    path = Path(tmp_path_factory.mktemp("fuzz")) / f"input{suffix}"
    path.write_bytes(data)
    lines = editor_lines(data.decode("utf-8", "replace"))
    if suffix == ".scen":
        attempt(lambda _: read_scen(path), "", source=str(path), lines=lines)
    elif suffix == ".map":
        attempt(lambda _: load_maze(path, start=(0, 0), goal=(0, 1)), "", source=str(path), lines=lines)
    else:
        attempt(lambda _: load_maze(path), "", source=str(path), lines=lines)


def test_missing_and_unreadable_files_are_mazeplan_errors(tmp_path: Path) -> None:
    with pytest.raises(MazeplanError, match="nowhere.scen: no such file"):
        read_scen(tmp_path / "nowhere.scen")
    with pytest.raises(FormatError, match="not a UTF-8 text file"):
        (tmp_path / "bad.scen").write_bytes(b"version 1\n\xff\xfe\n")
        read_scen(tmp_path / "bad.scen")
    with pytest.raises(MazeplanError, match="cannot read"):
        load_maze(tmp_path)


# --- regressions: each input below once escaped as another exception, a wrong line or a lossy round trip ----


@pytest.mark.parametrize(("parse", "text", "message"), [
    (parse_text, "\x850", "line 1: unknown cell '\\x85'"),  # \x85 is no line break in a file: not "line 2"
    (parse_text, "S.\u2028G\n", "line 1: unknown cell '\\u2028'"),
    (parse_map, "type\x850", "line 1: expected 'type', 'height', 'width' or 'map'"),
    (parse_text, "%terrain free . passable=false\nS.G\n", "start (0, 0) is on impassable terrain 'free'"),
    (parse_text, "%terrain mud m\n%terrain mud n\nS.G\n", "line 2: terrain name 'mud' is declared twice"),
    (parse_text, "%terrain mud m\n%terrain clay m\nS.G\n", "line 2: terrain symbol 'm' is used by both"),
    (parse_json, '{"rows": ["S.G"], "terrain": [{"name": 5, "symbol": "m"}]}', "'name' must be a str"),
    (parse_json, '{"rows": ["S.G"], "terrain": [{"name": "mud", "symbol": "m", "slip": "x"}]}', "'slip' must be"),
    (parse_json, '{"rows": ["..G"], "start": [0.5, 0]}', "'start' must be [row, col] (two integers)"),
    (parse_json, '{"rows": ["..G"], "start": [1e999, 0]}', "'start' must be [row, col]"),
    (parse_json, '{"rows": ["..G"], "start": [true, 0]}', "'start' must be [row, col]"),
    (parse_json, '{"rows": ["S.S.G"]}', "rows[0] has a second start 'S' at column 2"),
    (parse_json, '{"rows": ["S..G"], "start": [0, 1]}', "'start' (0, 1) and 'S' in rows at (0, 0) disagree"),
    (parse_json, '{"rows": ["S.G"], "name": 7}', "'name' must be a string"),
    (parse_json, '{"rows": ["S.G"], "colour": "red"}', "unknown field 'colour'"),
    (parse_json, '{"rows": [""]}', "rows[0] is empty"),
    (parse_scen, "version 1\n0 m.map 0 3 0 0 0 0 1\n", "line 2: map width and height must be positive"),
    (parse_scen, "version 1\n0 m.map 4 3 0 0 9 9 1\n", "line 2: start (0, 0) or goal (9, 9)"),
    (parse_scen, "version 1\n0 m.map 4 3 0 0 1 1 nan\n", "line 2: the optimal length must be a finite number"),
    (parse_scen, "version 1\n0 m.map 4 3 0 0 1 1 -2\n", "line 2: the optimal length must be a finite number"),
    (parse_map, "type octile\nheight 1\nwidth 1\nmap\n.\n..\n", "line 6: unexpected text after the 1 grid rows"),
])
def test_regressions_found_by_fuzzing(parse: Callable[..., Any], text: str, message: str) -> None:
    with pytest.raises(FormatError) as err:
        parse(text, SOURCE)
    assert str(err.value).startswith(SOURCE) and message in str(err.value), str(err.value)


def test_text_round_trip_keeps_every_digit_of_a_penalty() -> None:
    text = "%terrain mud m passable=true penalty=-3.1234567 slip=0.123456789\nS.mG\n"
    maze = parse_text(text)
    assert format_text(maze) == text and parse_text(format_text(maze)).legend == maze.legend
    assert format_text(parse_text("%terrain mud m penalty=-3\nSmG\n")).startswith(
        "%terrain mud m passable=true penalty=-3 slip=0\n")


def test_a_start_outside_a_loaded_map_names_the_file(tmp_path: Path) -> None:
    path = tmp_path / "m.map"
    path.write_text("type octile\nheight 1\nwidth 2\nmap\n..\n")
    with pytest.raises(MazeplanError, match=r"m\.map: maze 'm': goal \(5, 5\) is outside the 1 x 2 grid"):
        load_maze(path, start=(0, 0), goal=(5, 5))


def test_crlf_files_parse_and_count_lines_like_an_editor(tmp_path: Path) -> None:
    path = tmp_path / "m.txt"
    path.write_bytes(b"S.#\r\n.oG\r\n")
    assert load_maze(path).shape == (2, 3)
    path.write_bytes(b"S.#\r\n.xG\r\n")
    with pytest.raises(FormatError, match="line 2: unknown cell 'x'"):
        load_maze(path)
