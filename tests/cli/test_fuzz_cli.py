"""Hypothesis fuzzing of the command line: argument lists built from the parser's own options.

For each fuzzed subcommand, every option the parser knows is left out or given a value drawn by
its type: valid ones (small mazes, cells inside them, probabilities, file names in a scratch
folder) and invalid ones (junk text, negative and huge numbers, nan and inf, folders, missing
folders, binary files). Every run must end in exit 0, exit 1 with its one-line reason, or exit 2
with one line ``mazeplan: error: ...`` and the scratch folder unchanged; never an exception,
never a hang (each run under an alarm). ``MAZEPLAN_FUZZ_EXAMPLES`` scales the examples (default
150, spread over the commands: 45 solve, 38 generate, 22 show, 15 study show, 12 tune, 6 tune-train).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import os
import tempfile
import warnings
from pathlib import Path
from typing import Any
from unittest import mock

from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from hangs import alarm
from mazeplan.cli import build_parser, main
from mazeplan.cli.parser import Parser

EXAMPLES = int(os.environ.get("MAZEPLAN_FUZZ_EXAMPLES", "150"))
#: Share of the examples per command (a tune run costs a second, tune-train fits a model: fewer).
COMMANDS = {"solve": 0.3, "show": 0.15, "generate": 0.25, "tune": 0.08, "tune-train": 0.04, "study": 0.1}
SECONDS = 30
MAZE = "#######\n#S.b.G#\n#.#o#.#\n#.....#\n#######\n"
MAP = "type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\nT..S\n"
SCEN = "version 1\n0\tm.map\t4\t3\t0\t0\t3\t2\t3.82842712\n"
#: Files of the scratch folder each run starts from.
FILES: dict[str, str | bytes] = {"maze.txt": MAZE, "m.map": MAP, "m.map.scen": SCEN, "junk.bin": bytes(range(256)),
                                 "notes.db": "not a database\n", "empty.txt": "",
                                 "maze.json": '{"rows": ["S.o", "#.G"]}'}
#: Options whose values name files or folders.
PATHS = {"maze", "mazes", "output", "plot", "store", "path_out", "scen", "model", "scenario", "terrain_layer", "out",
         "cache", "write_model", "write_record"}
#: Counts kept small when valid, so that a run stays short.
SMALL = {"budget": (1, 3), "points": (2, 12), "top": (1, 5), "batch": (1, 4), "rows": (5, 24), "cols": (5, 24),
         "lanes": (2, 4), "lane_width": (1, 3), "corridor_width": (1, 3), "room_size": (1, 5)}

junk = st.sampled_from(["", "x", "-", "--", "1,", ",", "1,2,3", "0x10", "1e999", "-1e308", "nan", "inf", "-inf",
                        "10" * 30, "é", "\x00", "=", "a=b=c", " 1", "-0"]) | st.text(max_size=8)
floats = st.floats(allow_nan=True, allow_infinity=True) | st.sampled_from([0.0, 1.0, 0.5, 0.999, -1.0, 1e-300, 2.0])
names = st.sampled_from(["free", "wall", "speed_bump", "oil", "swamp", "lava", "", "tree"])


def subparser(command: str) -> Parser:
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    parser = sub.choices[command]
    if command == "study":
        parser = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction)).choices["show"]
    parser.format_usage()  # adds the options it defers
    return parser  # type: ignore[return-value]


def path_values(folder: Path) -> st.SearchStrategy[str]:
    names_ = ["maze.txt", "m.map", "maze.json", "m.map.scen", "junk.bin", "notes.db", "empty.txt", "new.txt",
              "new.json", "new.map", "new.png", "new.svg", "new.db", "new.csv", "none/x.txt", ".", "missing.txt",
              "s.db"]
    return st.sampled_from([str(folder / n) for n in names_]) | st.sampled_from(["-", "", "/dev/null"])


#: Valid files for the options that name one (options missing here are left out of valid runs).
VALID_PATHS = {"maze": ["maze.txt", "maze.json", "maze.txt", "-"], "mazes": ["maze.txt", "maze.json"],
               "output": ["new.txt", "new.json", "new.map", "new.yaml", "maze.txt"], "plot": ["new.png", "new.svg"],
               "store": ["s.db", "new.db"], "path_out": ["new.csv", "new.json"], "scen": ["m.map.scen"]}
#: Valid values of the numeric options that are not counts.
VALID_NUMBERS = {"gamma": st.sampled_from([0.5, 0.9, 0.95, 0.99, 1.0]), "theta": st.sampled_from([1e-2, 1e-6, 1e-9]),
                 "reward_step": st.sampled_from([-1.0, -2.5, -0.1]), "reward_goal": st.sampled_from([0.0, 10.0, 200.0]),
                 "reward_wall": st.sampled_from([-1.0, -5.0]), "scen_index": st.just(0), "seed": st.integers(0, 9),
                 "wall_fraction": st.floats(0, 0.4), "bump_fraction": st.floats(0, 0.2),
                 "oil_fraction": st.floats(0, 0.2), "cell_size": st.just(1.0)}


def value(draw: st.DrawFn, action: argparse.Action, folder: Path, valid: bool) -> str | None:
    """A value for ``action``, by its type and name: valid (or None: leave it out) or anything."""
    dest, kind = action.dest, getattr(action.type, "__name__", str(action.type))
    if not valid and draw(st.integers(0, 4)) == 0:
        return draw(junk)
    if action.choices is not None:
        return str(draw(st.sampled_from(sorted(map(str, action.choices)))))
    if dest in PATHS:
        if not valid:
            return draw(path_values(folder))
        if dest not in VALID_PATHS:
            return None
        name = draw(st.sampled_from(VALID_PATHS[dest]))
        return name if name == "-" else str(folder / name)
    if dest in SMALL:
        low, high = SMALL[dest]
        return str(draw(st.integers(low, high) if valid else st.integers(low, high) | st.integers(-3, 0)
                        | st.just(10**12)))
    if valid and dest in VALID_NUMBERS:
        return repr(draw(VALID_NUMBERS[dest]))
    if kind == "cell":
        rows, cols = (st.integers(1, 3), st.integers(1, 5)) if valid else (st.integers(-2, 7), st.integers(-2, 8))
        return f"{draw(rows)},{draw(cols)}"
    if kind == "named_number":
        if not valid:
            return f"{draw(names)}={draw(floats)}"
        number = st.floats(-10, 0) if "penalty" in dest else st.floats(0, 1)
        return f"{draw(st.sampled_from(['speed_bump', 'oil', 'free']))}={draw(number)}"
    if valid:
        return None
    if kind == "point":
        return f"{draw(floats)},{draw(floats)}"
    if kind in ("float",) or dest in ("gamma", "theta", "cell_size"):
        return repr(draw(floats))
    return str(draw(st.integers(-5, 40) | st.integers()))


@st.composite
def command_lines(draw: st.DrawFn, command: str, folder: Path) -> list[str]:
    """An argument list: in a valid run (half of them) few options with valid values, else anything."""
    parser = subparser(command)
    valid = draw(st.booleans())
    head = ["study", "show"] if command == "study" else [command]
    argv: list[str] = []
    for action in parser._actions:
        if isinstance(action, argparse._HelpAction) or action.dest in ("workers", "no_progress"):
            continue
        if not action.option_strings:  # positional: always there
            count = 2 if action.nargs == "+" and command == "tune-train" else 1
            argv += [value(draw, action, folder, valid) or str(folder / "maze.txt") for _ in range(count)]
            continue
        if not action.required and draw(st.integers(0, 3 if valid else 1)) != 0:
            continue
        given = value(draw, action, folder, valid) if action.nargs != 0 else ""
        if given is None:
            continue
        flag = draw(st.sampled_from(action.option_strings))
        if action.nargs == 0:
            argv.append(flag)
        elif draw(st.booleans()):
            argv.append(f"{flag}={given}")
        else:
            argv += [flag, given]
    if any(a.dest == "workers" for a in parser._actions):
        argv += ["--workers", "1" if valid else draw(st.sampled_from(["1", "1", "0", "x"]))]
    if any(a.dest == "no_progress" for a in parser._actions):
        argv.append("--no-progress")
    event("valid run" if valid else "mixed run")
    return head + argv


def snapshot(folder: Path) -> dict[str, bytes | None]:
    return {str(p.relative_to(folder)): (p.read_bytes() if p.is_file() else None) for p in sorted(folder.rglob("*"))}


def check_run(argv: list[str], folder: Path) -> None:
    before = snapshot(folder)
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err), warnings.catch_warnings(), \
            mock.patch("sys.stdin", io.StringIO(MAZE)), contextlib.chdir(folder):  # relative names land there
        warnings.simplefilter("ignore")  # the command line prints warnings as lines; here they are not the point
        try:
            with alarm(SECONDS):
                code = main(argv)
        except SystemExit as stop:  # argparse: --help, or a bad argument
            code = int(stop.code or 0)
    lines = [x for x in err.getvalue().splitlines() if not x.startswith(("mazeplan: note:", "mazeplan: warning:"))]
    event(f"{argv[0]} exit {code}")
    assert code in (0, 1, 2), (argv, code, err.getvalue())
    if code == 2:
        event(f"{argv[0]} error: {' '.join(lines[0].split()[2:6]) if lines else ''}")
        assert len(lines) == 1 and lines[0].startswith("mazeplan: error: "), (argv, err.getvalue())
        assert snapshot(folder) == before, (argv, "an error left files written", lines)
    if code == 1:
        assert len(lines) == 1 and lines[0].startswith("mazeplan: "), (argv, err.getvalue())


def reset(folder: Path) -> None:
    for p in sorted(folder.rglob("*"), reverse=True):
        p.unlink() if p.is_file() else p.rmdir()
    for name, data in FILES.items():
        (folder / name).write_bytes(data if isinstance(data, bytes) else data.encode())


def fuzz_test(command: str) -> Any:
    """The property test of one command: every run ends in exit 0, 1 or one-line exit 2."""
    folder = Path(tempfile.mkdtemp(prefix=f"mazeplan-fuzz-{command}-"))

    @settings(max_examples=max(4, round(EXAMPLES * COMMANDS[command])), deadline=None, database=None,
              suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
    @given(data=st.data())
    def test(data: st.DataObject) -> None:
        reset(folder)
        if command == "study":
            with contextlib.redirect_stdout(io.StringIO()):
                assert main(["tune", str(folder / "maze.txt"), "--strategy", "random", "--budget", "2", "--store",
                             str(folder / "s.db"), "--workers", "1", "--no-progress"]) == 0
        check_run(data.draw(command_lines(command, folder)), folder)

    test.__name__ = f"test_{command.replace('-', '_')}_ends_in_exit_0_1_or_one_line_exit_2"
    return test


for _command in COMMANDS:
    _test = fuzz_test(_command)
    globals()[_test.__name__] = _test
