"""The SQLite study store: one row per study, one row (one transaction) per finished trial.

WAL journal, so a ``kill -9`` loses at most the trials in flight; the file can be read while a
study writes to it.
"""

from __future__ import annotations

import json
import sqlite3
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mazeplan.errors import MazeplanError
from mazeplan.scenario import Outcome

_SCHEMA = """
CREATE TABLE IF NOT EXISTS studies (
    id INTEGER PRIMARY KEY, key TEXT UNIQUE NOT NULL, maze TEXT NOT NULL, strategy TEXT NOT NULL,
    seed INTEGER NOT NULL, space TEXT NOT NULL, scenario TEXT NOT NULL, created REAL NOT NULL);
CREATE TABLE IF NOT EXISTS trials (
    study INTEGER NOT NULL REFERENCES studies(id), number INTEGER NOT NULL, design TEXT NOT NULL,
    outcome TEXT NOT NULL, cache_hit INTEGER NOT NULL, strategy TEXT NOT NULL, seed INTEGER NOT NULL,
    seconds REAL NOT NULL, finished REAL NOT NULL, PRIMARY KEY (study, number));
"""


@dataclass(frozen=True)
class StoredTrial:
    """One finished trial as stored."""

    number: int
    design: dict[str, float]
    outcome: Outcome
    cache_hit: bool
    seconds: float


@dataclass(frozen=True)
class StudyInfo:
    """One study row."""

    id: int
    key: str
    maze: str
    strategy: str
    seed: int
    space: dict[str, Any]
    scenario: dict[str, Any]


class Store:
    """A study store file (``--store study.db``).

    Example:
        >>> import tempfile, os
        >>> with tempfile.TemporaryDirectory() as d:
        ...     with Store(os.path.join(d, "s.db")) as s:
        ...         sid = s.study_id("k", "maze", "random", 0, {}, {})
        ...         s.studies()[0].strategy
        'random'
    """

    def __init__(self, path: str | Path, create: bool = True):
        self.path = str(path)
        if not create and not Path(self.path).is_file():
            raise MazeplanError(f"{self.path}: no such study store")
        if create and not Path(self.path).parent.is_dir():
            raise MazeplanError(f"{self.path}: the folder {Path(self.path).parent} does not exist")
        try:
            self._db = sqlite3.connect(self.path, timeout=30.0, isolation_level=None)
            self._set_up()
        except sqlite3.DatabaseError as err:
            raise MazeplanError(f"{self.path}: not a mazeplan study store ({err})") from None

    def _set_up(self, patience: float = 30.0) -> None:
        """WAL mode and the schema; switching a new file to WAL does not wait for a busy lock, so
        processes opening one new store at the same moment retry here."""
        deadline = time.monotonic() + patience
        while True:
            try:
                self._db.execute("PRAGMA journal_mode=WAL")
                self._db.execute("PRAGMA synchronous=NORMAL")
                self._db.executescript(_SCHEMA)
                return
            except sqlite3.OperationalError as err:
                if "locked" not in str(err) or time.monotonic() > deadline:
                    raise
                time.sleep(0.05)

    def __enter__(self) -> Store:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Close the file."""
        self._db.close()

    def study_id(self, key: str, maze: str, strategy: str, seed: int, space: dict[str, Any],
                 scenario: dict[str, Any]) -> int:
        """The id of the study with ``key``, created if new (safe when processes race to create it)."""
        with self._transaction():
            self._db.execute(
                "INSERT OR IGNORE INTO studies (key, maze, strategy, seed, space, scenario, created) "
                "VALUES (?, ?, ?, ?, ?, ?, ?)",
                (key, maze, strategy, seed, json.dumps(space), json.dumps(scenario), time.time()))
            row = self._db.execute("SELECT id FROM studies WHERE key = ?", (key,)).fetchone()
        return int(row[0])

    def studies(self) -> list[StudyInfo]:
        """Every study, oldest first."""
        rows = self._db.execute("SELECT id, key, maze, strategy, seed, space, scenario FROM studies ORDER BY id")
        return [StudyInfo(r[0], r[1], r[2], r[3], r[4], json.loads(r[5]), json.loads(r[6])) for r in rows]

    def add_trial(self, study: int, number: int, design: dict[str, float], outcome: Outcome, cache_hit: bool,
                  strategy: str, seed: int, seconds: float) -> None:
        """Store one finished trial in its own transaction."""
        with self._transaction():
            self._db.execute(
                "INSERT OR REPLACE INTO trials (study, number, design, outcome, cache_hit, strategy, seed, seconds, "
                "finished) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)",
                (study, number, json.dumps(design), json.dumps(outcome.to_dict()), int(cache_hit), strategy, seed,
                 seconds, time.time()))

    def trials(self, study: int) -> list[StoredTrial]:
        """The study's finished trials by number."""
        return list(self._iter_trials(study))

    def _iter_trials(self, study: int) -> Iterator[StoredTrial]:
        rows = self._db.execute("SELECT number, design, outcome, cache_hit, seconds FROM trials WHERE study = ? "
                                "ORDER BY number", (study,))
        for number, design, outcome, hit, seconds in rows:
            yield StoredTrial(int(number), json.loads(design), Outcome.from_dict(json.loads(outcome)), bool(hit),
                              float(seconds))

    class _Tx:
        def __init__(self, db: sqlite3.Connection):
            self.db = db

        def __enter__(self) -> None:
            self.db.execute("BEGIN IMMEDIATE")

        def __exit__(self, exc_type: object, *rest: object) -> None:
            self.db.execute("ROLLBACK" if exc_type else "COMMIT")

    def _transaction(self) -> Store._Tx:
        return Store._Tx(self._db)
