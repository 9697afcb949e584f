"""The study store's file: marker and version, read-only opening, and refusing anything else untouched."""

from __future__ import annotations

import contextlib
import hashlib
import os
import sqlite3
import stat
import subprocess
from collections.abc import Iterator
from pathlib import Path

import pytest

from mazeplan.cli import main
from mazeplan.tune.store_file import APPLICATION_ID, SCHEMA_VERSION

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


def test_a_new_store_carries_the_marker_and_version(tmp_path, maze, capsys):
    store = tmp_path / "s.db"
    assert tune(capsys, maze, store)[0] == 0
    with contextlib.closing(sqlite3.connect(store)) as db:
        assert db.execute("PRAGMA application_id").fetchone()[0] == APPLICATION_ID
        assert db.execute("PRAGMA user_version").fetchone()[0] == SCHEMA_VERSION


@pytest.mark.parametrize("tables", [["CREATE TABLE trials (id INTEGER, payload TEXT)"],
                                    ["CREATE TABLE notes (x)", "INSERT INTO notes VALUES (1)"]])
def test_another_programs_database_is_refused_untouched(tmp_path, maze, capsys, tables):
    store = tmp_path / "theirs.db"
    with contextlib.closing(sqlite3.connect(store)) as db:
        for statement in tables:
            db.execute(statement)
        db.commit()
    before = digest(store)
    one_line_error(*tune(capsys, maze, store)[::2], "not a mazeplan study store; it was left untouched")
    one_line_error(*cli(capsys, "study", "show", store)[::2], "not a mazeplan study store")
    assert digest(store) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["lanes.txt", "theirs.db"]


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
        one_line_error(*tune(capsys, maze, store)[::2], message)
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


def test_a_store_from_before_the_marker_is_read_and_upgraded(tmp_path, maze, capsys):
    store = tmp_path / "old.db"
    with contextlib.closing(sqlite3.connect(store)) as db:  # the schema mazeplan wrote before the marker
        db.executescript("""
            CREATE TABLE studies (id INTEGER PRIMARY KEY, key TEXT UNIQUE NOT NULL, maze TEXT NOT NULL,
                strategy TEXT NOT NULL, seed INTEGER NOT NULL, space TEXT NOT NULL, scenario TEXT NOT NULL,
                created REAL NOT NULL);
            CREATE TABLE trials (study INTEGER NOT NULL REFERENCES studies(id), number INTEGER NOT NULL,
                design TEXT NOT NULL, outcome TEXT NOT NULL, cache_hit INTEGER NOT NULL, strategy TEXT NOT NULL,
                seed INTEGER NOT NULL, seconds REAL NOT NULL, finished REAL NOT NULL, PRIMARY KEY (study, number));
            INSERT INTO studies VALUES (1, 'k', 'old maze', 'random', 0, '{}', '{}', 0);""")
    code, out, _ = cli(capsys, "study", "show", store)
    assert code == 0 and "old maze (maze hash not stored)" in out
    assert tune(capsys, maze, store)[0] == 0
    code, out, _ = cli(capsys, "study", "show", store)
    assert code == 0 and "old maze (maze hash not stored)" in out and "lanes (maze " in out
    with contextlib.closing(sqlite3.connect(store)) as db:
        assert db.execute("PRAGMA application_id").fetchone()[0] == APPLICATION_ID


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
