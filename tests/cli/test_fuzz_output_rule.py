"""Hypothesis fuzzing of the output rule: any output option, any file already there (or the input itself): the
input is never replaced, a file of another kind only with --force, a refused command changes nothing, and no
temporary file is left. ``MAZEPLAN_FUZZ_EXAMPLES`` scales the number of examples (default 150).
"""

from __future__ import annotations

import os
import warnings

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hangs import alarm
from mazeplan import parse_text

EXAMPLES = int(os.environ.get("MAZEPLAN_FUZZ_EXAMPLES", "150"))
FUZZ = settings(max_examples=EXAMPLES, deadline=None, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
MAZE = parse_text("#######\n#S.b.o#\n#.##..#\n#..o.G#\n#######")

KINDS = ["none", "path", "figure", "maze", "junk", "settings"]
COMMANDS = {"--path-out": ["out.json", "out.yaml", "out.csv"], "--plot": ["out.png", "out.svg"],
            "-o": ["out.txt", "out.json", "out.yaml"]}


def _fill(folder, name, kind):
    from mazeplan.formats import save_maze
    from mazeplan.formats.frame import MapFrame
    from mazeplan.formats.paths import write_path
    from mazeplan.plot import save_figure

    target = folder / name
    if kind == "path" and target.suffix in (".json", ".yaml", ".csv"):
        write_path(target, [(1, 1), (1, 2)], MapFrame(rows=3, cols=5))
    elif kind == "figure" and target.suffix in (".png", ".svg"):
        from matplotlib.figure import Figure

        save_figure(Figure(figsize=(1, 1)), target)
    elif kind == "maze" and target.suffix in (".txt", ".json"):
        save_maze(MAZE, target)
    elif kind == "junk":
        target.write_bytes(bytes(range(256)))
    elif kind == "settings":
        target.write_text('{"theme": "dark"}\n' if target.suffix == ".json" else "use_sim_time: true\n")


@FUZZ
@given(option=st.sampled_from(sorted(COMMANDS)), data=st.data(), force=st.booleans(), kind=st.sampled_from(KINDS),
       into_input=st.booleans())
def test_fuzz_no_output_loses_a_file(tmp_path_factory, option, data, force, kind, into_input):
    """Any output option, any existing file there (or the input itself): the input is never replaced, a file
    of another kind only with --force, and a refused command changes nothing."""
    from mazeplan.cli import main
    from mazeplan.formats import save_maze

    folder = tmp_path_factory.mktemp("out")
    maze = folder / "m.json"
    save_maze(MAZE, maze)
    name = data.draw(st.sampled_from(COMMANDS[option]))
    _fill(folder, name, kind)
    target = "m.json" if into_input else name
    before = {p.name: p.read_bytes() for p in folder.iterdir()}
    argv = (["generate", "multi-lane", "-o", str(folder / target)] if option == "-o"
            else ["solve", str(maze), option, str(folder / target)]) + (["--force"] if force else [])
    with alarm(60), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            code = main(argv)
        except SystemExit as stop:
            code = int(stop.code or 0)
    after = {p.name: p.read_bytes() for p in folder.iterdir() if p.is_file()}
    if option != "-o":  # generate reads no file: a maze at -o is its own kind of output, replaced
        assert after["m.json"] == before["m.json"], "the input was replaced"
    if code == 2:
        assert after == before
    elif target == name and target in before and kind in ("junk", "settings") and not force:
        pytest.fail(f"{argv}: replaced a {kind} file without --force")
    assert not [p for p in folder.iterdir() if p.name.startswith(".") or p.name.endswith(".tmp")]
