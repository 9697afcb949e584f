import contextlib
import json
import sqlite3

import pytest

from mazeplan.cli import main
from mazeplan.tune.space import default_space

SMALL = "S...#....\n.##.#.b#.\n.o..b..o.\n.#b##.#..\n...o...bG\n"
OTHER = "S..b.....\n.#.#.##o.\n.o..b....\n.#.##.#b.\n..o.....G\n"


@pytest.fixture
def mazes(tmp_path):
    a, b = tmp_path / "a.txt", tmp_path / "b.txt"
    a.write_text(SMALL)
    b.write_text(OTHER)
    return str(a), str(b)


def test_tune_json_and_study_show(tmp_path, mazes, capsys):
    store = str(tmp_path / "s.db")
    assert main(["tune", *mazes, "--strategy", "random", "--budget", "6", "--store", store, "--json",
                 "--workers", "1"]) == 0
    lines = [json.loads(x) for x in capsys.readouterr().out.splitlines()]
    assert len(lines) == 2
    for rep in lines:
        assert rep["evaluations"] == 6 and rep["store"] == store and "cache_hits" in rep and "seconds" in rep
        assert {"success_probability", "expected_true_cost", "expected_true_return", "path_steps", "iterations",
                "sweeps"} <= set(rep["best"]["outcome"])
        assert set(rep["best"]["design"]) >= {"gamma", "penalty.speed_bump"}
    assert main(["study", "show", store, "--top", "3"]) == 0
    text = capsys.readouterr().out
    assert "R0" in text and "R2" in text and "strategy random" in text
    # a rerun resumes: nothing new to evaluate for the same budget
    assert main(["tune", mazes[0], "--strategy", "random", "--budget", "6", "--store", store, "--json",
                 "--workers", "1"]) == 0
    assert json.loads(capsys.readouterr().out)["resumed_trials"] == 6


def test_tune_train_then_ordinal_with_model(tmp_path, mazes, capsys):
    model = str(tmp_path / "m.json")
    assert main(["tune-train", *mazes, "-o", model, "--points", "60", "--workers", "1"]) == 0
    assert "wrote" in capsys.readouterr().out
    assert main(["tune", mazes[0], "--model", model, "--budget", "5", "--json", "--workers", "1"]) == 0
    assert json.loads(capsys.readouterr().out)["evaluations"] == 5


@pytest.mark.parametrize("args, message", [
    (["tune", "{a}", "--budget", "0"], "--budget must be a positive"),
    (["tune", "{a}", "--store", "/no/such/dir/s.db"], "does not exist"),
    (["tune", "{a}", "--model", "{a}"], "not JSON"),
    (["tune", "{a}", "--scenario", "{a}"], "not JSON"),
    (["tune", "{a}", "--address", "x:1"], "--address needs --engine ray"),
    (["tune", "{a}", "--strategy", "random", "--model", "{a}"], "not JSON"),
    (["tune-train", "{a}", "-o", "{tmp}/m.json"], "at least 2"),
    (["study", "show", "{tmp}/none.db"], "no such study store"),
])
def test_bad_input_is_one_line(tmp_path, mazes, capsys, args, message):
    argv = [x.format(a=mazes[0], tmp=tmp_path) for x in args]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("mazeplan: error:") and message in err and "\n" not in err


def test_a_budget_beyond_the_design_space_is_noted(tmp_path, mazes, capsys):
    foreign = tmp_path / "theirs.db"
    with contextlib.closing(sqlite3.connect(foreign)) as db:  # refused after the note, so nothing runs
        db.execute("CREATE TABLE notes (x)")
    assert main(["tune", mazes[0], "--budget", "100000", "--store", str(foreign), "--workers", "1"]) == 2
    note, error = capsys.readouterr().err.splitlines()
    size = default_space().size
    assert note == (f"mazeplan: note: --budget 100000 is more than the {size} points of the design space; each study "
                    f"stops after at most {size} evaluations")
    assert error.startswith("mazeplan: error: ") and "not a mazeplan study store" in error
