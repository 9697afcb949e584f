"""The study store's file (Optuna's RDB storage on SQLite): marker and version, read-only opening, refusing anything
else untouched, and converting the store format before."""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import sqlite3
import stat
import subprocess
from collections.abc import Iterator
from pathlib import Path

import optuna
import pytest

from mazeplan.cli import main
from mazeplan.tune.store._file import APPLICATION_ID, SCHEMA_VERSION

OLD_STORE = Path(__file__).resolve().parents[2] / "data" / "study" / "store_v1.db"

MAZE = "S...#....\n.##.#.b#.\n.o..b..o.\n.#b##.#..\n...o...bG\n"
OTHER = "S..b.....\n.#.#.##o.\n.o..b....\n.#.##.#b.\n..o.....G\n"


@contextlib.contextmanager
def unwritable(*paths: Path) -> Iterator[None]:
    """Make files and folders unwritable, even for root (``chattr +i``; else the permission bits)."""
    done: list[tuple[Path, bool, int]] = []
    try:
        for p in paths:
            mode = p.stat().st_mode
            immutable = subprocess.run(["chattr", "+i", str(p)], capture_output=True).returncode == 0
            if not immutable:
                p.chmod(mode & ~(stat.S_IWUSR | stat.S_IWGRP | stat.S_IWOTH))
            done.append((p, immutable, mode))
        yield
    finally:
        for p, immutable, mode in done:
            if immutable:
                subprocess.run(["chattr", "-i", str(p)], check=True)
            p.chmod(mode)


def digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def cli(capsys: pytest.CaptureFixture[str], *args: object) -> tuple[int, str, str]:
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def one_line_error(code: int, err: str, message: str) -> None:
    assert code == 2, err
    assert err.startswith("mazeplan: error: ") and err.count("\n") == 1 and message in err, err


@pytest.fixture
def maze(tmp_path: Path) -> Path:
    path = tmp_path / "lanes.txt"
    path.write_text(MAZE)
    return path


def tune(capsys: pytest.CaptureFixture[str], maze: Path, store: Path, budget: int = 3) -> tuple[int, str, str]:
    return cli(capsys, "tune", maze, "--strategy", "random", "--budget", budget, "--store", store, "--workers", 1,
               "--no-progress")


def test_a_new_store_carries_the_marker_and_version_and_is_an_optuna_storage(tmp_path, maze, capsys):
    store = tmp_path / "s.db"
    assert tune(capsys, maze, store)[0] == 0
    with contextlib.closing(sqlite3.connect(store)) as db:
        assert db.execute("PRAGMA application_id").fetchone()[0] == APPLICATION_ID
        assert db.execute("PRAGMA user_version").fetchone()[0] == SCHEMA_VERSION == 2
    study = optuna.load_study(study_name=None, storage=f"sqlite:///{store}")
    assert len(study.trials) == 3 and study.user_attrs["maze"] == "lanes" and study.user_attrs["strategy"] == "random"


@pytest.mark.parametrize("tables", [["CREATE TABLE trials (id INTEGER, payload TEXT)"],
                                    ["CREATE TABLE notes (x)", "INSERT INTO notes VALUES (1)"]])
def test_another_programs_database_is_refused_untouched(tmp_path, maze, capsys, tables):
    store = tmp_path / "theirs.db"
    with contextlib.closing(sqlite3.connect(store)) as db:
        for statement in tables:
            db.execute(statement)
        db.commit()
    before = digest(store)
    one_line_error(*tune(capsys, maze, store)[::2], "not a mazeplan study store; it was left untouched (give another "
                   "--store)")
    code, _, err = cli(capsys, "study", "show", store)
    one_line_error(code, err, "not a mazeplan study store; it was left untouched")
    assert "--store" not in err  # study show has no such option
    assert digest(store) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["lanes.txt", "theirs.db"]


def test_a_plain_optuna_storage_is_refused_untouched(tmp_path, maze, capsys):
    store = tmp_path / "optuna.db"
    optuna.create_study(storage=f"sqlite:///{store}", study_name="theirs")
    before = digest(store)
    one_line_error(*tune(capsys, maze, store)[::2], "an Optuna storage not written by mazeplan")
    one_line_error(*cli(capsys, "study", "show", store)[::2], "an Optuna storage not written by mazeplan")
    assert digest(store) == before


def test_a_newer_schema_and_another_application_are_refused(tmp_path, maze, capsys):
    for name, pragma, message in (("newer.db", f"application_id = {APPLICATION_ID}", "newer mazeplan"),
                                  ("app.db", "application_id = 7", "another application")):
        store = tmp_path / name
        with contextlib.closing(sqlite3.connect(store)) as db:
            db.execute(f"PRAGMA {pragma}")
            db.execute(f"PRAGMA user_version = {SCHEMA_VERSION + 1}")
            db.execute("CREATE TABLE studies (x)")
            db.commit()
        before = digest(store)
        code, _, err = tune(capsys, maze, store)
        one_line_error(code, err, message)
        if name == "newer.db":  # one story: a store of a newer mazeplan, not "not a store"
            assert "not a mazeplan study store" not in err and "schema 3" in err
        assert digest(store) == before


def test_study_show_on_an_empty_or_text_file_writes_nothing(tmp_path, capsys):
    empty, text = tmp_path / "empty.db", tmp_path / "notes.db"
    empty.touch()
    text.write_text("not a database\n")
    one_line_error(*cli(capsys, "study", "show", empty)[::2], "an empty file, not a study store")
    one_line_error(*cli(capsys, "study", "show", text)[::2], "not a mazeplan study store (not an SQLite file")
    assert empty.stat().st_size == 0 and text.read_text() == "not a database\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["empty.db", "notes.db"]


def test_a_read_only_store_with_budget_left(tmp_path, maze, capsys):
    store = tmp_path / "s.db"
    assert tune(capsys, maze, store)[0] == 0
    before = digest(store)
    with unwritable(store):
        one_line_error(*tune(capsys, maze, store, budget=6)[::2], "the store cannot be written")
        code, out, _ = cli(capsys, "study", "show", store)
    assert code == 0 and "R0" in out and digest(store) == before


def test_study_show_in_a_read_only_folder(tmp_path, maze, capsys):
    folder = tmp_path / "shelf"
    folder.mkdir()
    store = folder / "s.db"
    assert tune(capsys, maze, store)[0] == 0
    names = sorted(os.listdir(folder))
    with unwritable(folder):
        code, out, err = cli(capsys, "study", "show", store, "--top", "2")
        assert code == 0 and "R1" in out, err
        one_line_error(*tune(capsys, maze, store, budget=6)[::2], "the store cannot be written")
        one_line_error(*tune(capsys, maze, folder / "new.db")[::2], "the store cannot be written")
    assert sorted(os.listdir(folder)) == names


def _old_rows(path: Path) -> list[tuple[str, int, str, str]]:
    """(maze, number, design, outcome) of every trial of an old-format store, read with sqlite3."""
    with contextlib.closing(sqlite3.connect(f"{path.as_uri()}?mode=ro&immutable=1", uri=True)) as db:
        rows = db.execute("SELECT s.maze, t.number, t.design, t.outcome FROM trials t JOIN studies s ON s.id = t.study "
                          "ORDER BY s.id, t.number").fetchall()
    return [(m, n, json.dumps(json.loads(d), sort_keys=True), json.dumps(json.loads(o), sort_keys=True))
            for m, n, d, o in rows]


def test_a_store_of_the_format_before_is_refused_until_migrated(tmp_path, maze, capsys):
    old = tmp_path / "old.db"
    old.write_bytes(OLD_STORE.read_bytes())
    before = digest(old)
    for argv in (["study", "show", old], ["tune", maze, "--strategy", "random", "--budget", 3, "--store", old]):
        one_line_error(*cli(capsys, *argv)[::2], f"convert it once: mazeplan study migrate {old} NEW.db")
    assert digest(old) == before and sorted(p.name for p in tmp_path.iterdir()) == ["lanes.txt", "old.db"]


def test_migrate_converts_every_trial_and_leaves_the_old_store_as_it_was(tmp_path, maze, capsys):
    old, new = tmp_path / "old.db", tmp_path / "new.db"
    old.write_bytes(OLD_STORE.read_bytes())
    before, mtime = digest(old), old.stat().st_mtime_ns
    code, out, err = cli(capsys, "study", "migrate", old, new)
    assert code == 0 and "3 studies, 16 trials" in out, err
    assert digest(old) == before and old.stat().st_mtime_ns == mtime
    storage = optuna.storages.RDBStorage(f"sqlite:///{new}")
    rows = sorted((s.user_attrs["maze"], t.user_attrs["mazeplan_number"], json.dumps(t.params, sort_keys=True),
                   json.dumps(t.user_attrs["mazeplan_outcome"], sort_keys=True))
                  for s in storage.get_all_studies() for t in storage.get_all_trials(s._study_id))
    storage.engine.dispose()
    assert rows == sorted(_old_rows(old))
    one_line_error(*cli(capsys, "study", "migrate", old, new)[::2], "exists; give a new file")
    one_line_error(*cli(capsys, "study", "migrate", new, tmp_path / "again.db")[::2], "nothing to convert")
    # the converted study of lanes (random, seed 0, batch 4) resumes: its 6 trials are not evaluated again
    code, out, err = cli(capsys, "tune", maze, "--strategy", "random", "--budget", 8, "--batch", 4, "--store", new,
                         "--workers", 1, "--no-progress", "--json")
    report = json.loads(out)
    assert code == 0 and report["resumed_trials"] == 6 and report["study_trials"] == 8, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["lanes.txt", "new.db", "old.db"]


def test_reading_never_writes(tmp_path, maze, capsys):
    store = tmp_path / "s.db"
    assert tune(capsys, maze, store)[0] == 0
    before, mtime, names = digest(store), store.stat().st_mtime_ns, sorted(os.listdir(tmp_path))
    assert cli(capsys, "study", "show", store)[0] == 0
    assert cli(capsys, "study", "show", f"sqlite:///{store}", "--json")[0] == 0
    assert cli(capsys, "study", "plot", store, "-o", tmp_path / "figs")[0] == 0
    assert digest(store) == before and store.stat().st_mtime_ns == mtime
    assert sorted(os.listdir(tmp_path)) == sorted([*names, "figs"])


def test_study_show_of_a_maze_names_no_option_it_lacks(tmp_path, maze, capsys):
    code, _, err = cli(capsys, "study", "show", maze)
    one_line_error(code, err, "not a mazeplan study store (not an SQLite file")
    assert "--store" not in err and "--storage" not in err


def test_study_show_tells_apart_mazes_that_share_a_name(tmp_path, capsys):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    (tmp_path / "a" / "m.txt").write_text(MAZE)
    (tmp_path / "b" / "m.txt").write_text(OTHER)
    store = tmp_path / "s.db"
    assert tune(capsys, tmp_path / "a" / "m.txt", store)[0] == 0
    assert tune(capsys, tmp_path / "b" / "m.txt", store)[0] == 0
    code, out, _ = cli(capsys, "study", "show", store)
    heads = [line for line in out.splitlines() if line.startswith("m (maze ")]
    assert code == 0 and len(heads) == 2 and heads[0] != heads[1]
    assert out.count("scenario: true world 4-connected, slip oil=0.3") == 2


def test_a_study_whose_maze_is_another_is_refused_untouched(tmp_path, maze, capsys):
    store = tmp_path / "s.db"
    assert tune(capsys, maze, store)[0] == 0
    storage = optuna.storages.RDBStorage(f"sqlite:///{store}")
    storage.set_study_user_attr(storage.get_all_studies()[0]._study_id, "maze_hash", "0123456789ab")  # edited
    storage.engine.dispose()
    before = digest(store)
    one_line_error(*tune(capsys, maze, store, budget=6)[::2], "holds another maze hash ('0123456789ab')")
    assert digest(store) == before
