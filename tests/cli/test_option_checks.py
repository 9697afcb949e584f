"""The commands' options: one without its partner is refused in one clear line, nothing is ignored, each help
names what the errors point at and every default, an unknown option points at the help, a store that is not
one says what it is."""

from __future__ import annotations

import pytest
from tests.cli import call

from mazeplan.cli import main

MAZE = "#####\n#S.G#\n#####\n"
MAP = "type octile\nheight 3\nwidth 5\nmap\n@@@@@\n@...@\n@@@@@\n"



@pytest.fixture
def folder(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "m.txt").write_text(MAZE)
    (tmp_path / "s.map").write_text(MAP)
    (tmp_path / "s.scen").write_text("version 1\n0\ts.map\t5\t3\t1\t1\t3\t1\t2\n")
    (tmp_path / "other.scen").write_text("version 1\n0\tother.map\t5\t3\t1\t1\t3\t1\t2\n")
    (tmp_path / "none.scen").write_text("version 1\n")
    (tmp_path / "gold.txt").write_text("%terrain gold g penalty=50\n#######\n#S.g..#\n#.###.#\n#....G#\n#######\n")
    assert main(["generate", "rooms", "-o", "r.yaml"]) == 0
    capsys.readouterr()
    return tmp_path


@pytest.mark.parametrize(("argv", "message"), [
    (["solve", "s.map", "--scen-index", "3"], "--scen-index 3 needs --scen FILE"),
    (["solve", "s.map", "--scen", "none.scen"], "none.scen: the scenario file has no problem lines"),
    (["solve", "s.map", "--scen", "other.scen"], "line 0 is a problem on map 'other.map', not on s.map"),
    (["show", "m.txt", "--gamma", "0.5"], "--gamma needs --path"),
    (["show", "m.txt", "--slip", "oil=0.5"], "--slip needs --path"),
    (["tune", "s.map", "--budget", "1"], "give --scen FILE or --start and --goal"),
    (["tune", "m.txt", "--start-xy", "1,1"], "--start-xy needs a ROS map (.yaml)"),
])
def test_options_without_their_partner_are_refused(capsys, folder, argv, message):
    code, out, err = call(capsys, *argv)
    assert code == 2 and err.count("\n") == 1 and message in err, err


@pytest.mark.parametrize("argv", [
    ["tune", "s.map", "--scen", "s.scen"],
    ["tune", "s.map", "--start", "1,1", "--goal", "1,3"],
    ["tune", "r.yaml"],  # generate writes the start and goal into the YAML
])
def test_tune_takes_what_its_help_says_it_takes(capsys, folder, argv):
    """tune's help names .map files but it refused them, pointing at --scen / --start it did not have."""
    code, out, err = call(capsys, *argv, "--strategy", "random", "--budget", "1", "--workers", "1", "--no-progress")
    assert code == 0, err
    assert "1 evaluations" in out


def test_tune_help_names_what_the_errors_point_at(capsys, folder):
    code, out, _ = call(capsys, "tune", "--help")
    for option in ("--scen", "--start", "--goal", "--start-xy", "--goal-xy", "--scen-index"):
        assert f"{option} " in out


def _parsers():
    import argparse

    from mazeplan.cli import build_parser

    todo = [build_parser()]
    while todo:
        p = todo.pop()
        p.format_help()  # adds the deferred options
        yield p
        for a in p._actions:
            if isinstance(a, argparse._SubParsersAction):
                todo.extend(a.choices.values())


def test_every_option_with_a_default_says_it_in_its_help():
    """'(default: see docs)', and --theta, --repeat, --timeout with none shown."""
    import argparse

    silent = [(p.prog, a.option_strings[0]) for p in _parsers() for a in p._actions
              if a.option_strings and a.default not in (None, False, argparse.SUPPRESS, []) and a.help
              and "default" not in a.help]
    assert silent == []
    assert all("see docs" not in (a.help or "") for p in _parsers() for a in p._actions)


def test_tune_help_states_the_default_world_it_runs():
    """Issue 18 item 5: --help states the default world (from the constants tune runs with)."""
    from mazeplan.tune.scenario import DEFAULT_REFERENCE, DEFAULT_TRUE_DYNAMICS

    tune = next(p for p in _parsers() if p.prog == "mazeplan tune")
    text = " ".join(next(a.help for a in tune._actions if "--scenario" in a.option_strings).split())
    assert f"slip oil={DEFAULT_TRUE_DYNAMICS.slip['oil']:g} ({DEFAULT_TRUE_DYNAMICS.slip_model})" in text
    assert f"wall bump {DEFAULT_REFERENCE.wall_bump:g}" in text and "merge over these" in text


def test_an_unknown_option_of_a_subcommand_points_at_its_help(capsys, folder):
    code, _, err = call(capsys, "solve", "m.txt", "--bogus")
    assert code == 2 and "(see 'mazeplan solve --help')" in err and err.count("\n") == 1


@pytest.mark.parametrize(("argv", "message"), [
    (["study", "show", "one.db"], "one.db: not a mazeplan study store (not an SQLite file: it does not start"),
    (["tune", "m.txt", "--store", "one.db", "--strategy", "random", "--budget", "1"], "(not an SQLite file"),
    (["study", "show", "fifo.db"], "fifo.db: not a mazeplan study store (not a regular file: a pipe"),
    (["tune", "m.txt", "--store", "fifo.db", "--strategy", "random", "--budget", "1"], "(not a regular file"),
])
def test_a_store_that_is_not_one_says_what_it_is(capsys, folder, argv, message):
    """Old messages: 'an SQLite file with no tables' (1 byte), 'disk I/O error' (a FIFO)."""
    import os

    (folder / "one.db").write_bytes(b"x")
    os.mkfifo(folder / "fifo.db")
    code, out, err = call(capsys, *argv)
    assert code == 2 and err.count("\n") == 1 and message in err, err
    assert (folder / "one.db").read_bytes() == b"x"


def test_a_study_is_keyed_on_the_models_content_not_its_path(capsys, folder):
    """'./model.json' and 'model.json' were two studies; a model retrained in place resumed the old one."""
    import json

    from mazeplan.tune.ordinal.model import default_model

    default_model().save(folder / "model.json")
    tune = ["tune", "m.txt", "--store", "s.db", "--budget", "2", "--workers", "1", "--no-progress", "--json"]
    first = json.loads(call(capsys, *tune, "--model", "model.json")[1])
    again = json.loads(call(capsys, *tune, "--model", "./model.json")[1])
    assert first["resumed_trials"] == 0 and again["resumed_trials"] == first["evaluations"] > 0
    data = json.loads((folder / "model.json").read_text())
    data["info"] = {**data.get("info", {}), "retrained": True}
    (folder / "model.json").write_text(json.dumps(data))
    code, out, err = call(capsys, *tune, "--model", "model.json")
    assert code == 0 and json.loads(out)["resumed_trials"] == 0, err


def test_tune_refuses_knobs_of_impassable_terrain_as_solve_does(capsys, folder):
    """tune tuned penalty.oil and slip.oil on a maze where oil is a wall; solve refuses --penalty oil=."""
    (folder / "imp.txt").write_text("%terrain oil o passable=false\nS.o.\n....\n...G\n")
    code, _, err = call(capsys, "solve", "imp.txt", "--penalty", "oil=-3")
    assert code == 2 and "oil is impassable" in err
    code, _, err = call(capsys, "tune", "m.txt", "imp.txt", "--strategy", "random", "--budget", "1")
    assert code == 2 and err.count("\n") == 1
    assert "imp.txt: knob 'penalty.oil': oil is impassable in this maze" in err
