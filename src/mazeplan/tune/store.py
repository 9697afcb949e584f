"""The SQLite study store: one row per study, one row (one transaction) per finished trial.

WAL journal, so a ``kill -9`` loses at most the trials in flight; the file can be read while a
study writes to it. The file carries a schema marker and version; :mod:`mazeplan.tune.store_file`
opens it and refuses anything else untouched (``read_only=True`` never writes).
"""

from __future__ import annotations

import contextlib
import json
import sqlite3
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mazeplan.tune.outcome import Outcome
from mazeplan.tune.store_file import StoreError, open_store, unwritable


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
    maze_hash: str = ""  # see store_file.maze_digest; empty in stores from before it was kept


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

    def __init__(self, path: str | Path, create: bool = True, read_only: bool = False):
        self.path = str(path)
        self._db = open_store(self.path, create=create, read_only=read_only)  # checked: see store_file

    def __enter__(self) -> Store:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Close the file."""
        self._db.close()

    def study_id(self, key: str, maze: str, strategy: str, seed: int, space: dict[str, Any],
                 scenario: dict[str, Any], maze_hash: str = "") -> int:
        """The id of the study with ``key``, created if new (safe when processes race to create it)."""
        with self._transaction():
            self._db.execute(
                "INSERT OR IGNORE INTO studies (key, maze, strategy, seed, space, scenario, created, maze_hash) "
                "VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                (key, maze, strategy, seed, json.dumps(space), json.dumps(scenario), time.time(), maze_hash))
            row = self._db.execute("SELECT id FROM studies WHERE key = ?", (key,)).fetchone()
        return int(row[0])

    def studies(self) -> list[StudyInfo]:
        """Every study, oldest first."""
        columns = "id, key, maze, strategy, seed, space, scenario, " + ("maze_hash" if self._has_hash else "''")
        with self._reading():
            rows = self._db.execute(f"SELECT {columns} FROM studies ORDER BY id").fetchall()
            return [StudyInfo(r[0], r[1], r[2], r[3], r[4], json.loads(r[5]), json.loads(r[6]), r[7]) for r in rows]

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
        with self._reading():
            return list(self._iter_trials(study))

    @property
    def _has_hash(self) -> bool:
        """Whether the studies table keeps maze hashes (a legacy store opened to read does not)."""
        return any(r[1] == "maze_hash" for r in self._db.execute("PRAGMA table_info(studies)"))

    @contextlib.contextmanager
    def _reading(self) -> Iterator[None]:
        """Rows that do not parse (a damaged store) as one clear error."""
        try:
            yield
        except (sqlite3.DatabaseError, ValueError) as err:  # ValueError: also bad JSON, a bad outcome record
            raise StoreError(f"{self.path}: a damaged study store ({err})") from None

    def _iter_trials(self, study: int) -> Iterator[StoredTrial]:
        rows = self._db.execute("SELECT number, design, outcome, cache_hit, seconds FROM trials WHERE study = ? "
                                "ORDER BY number", (study,))
        for number, design, outcome, hit, seconds in rows:
            yield StoredTrial(int(number), json.loads(design), Outcome.from_dict(json.loads(outcome)), bool(hit),
                              float(seconds))

    class _Tx:
        """``BEGIN IMMEDIATE`` ... ``COMMIT``; a store that cannot be written is one clear error."""

        def __init__(self, db: sqlite3.Connection, path: str):
            self.db, self.path = db, path

        def __enter__(self) -> None:
            try:
                self.db.execute("BEGIN IMMEDIATE")
            except sqlite3.OperationalError as err:
                raise unwritable(self.path, err) from None

        def __exit__(self, exc_type: object, *rest: object) -> None:
            try:
                self.db.execute("ROLLBACK" if exc_type else "COMMIT")
            except sqlite3.OperationalError as err:
                if not exc_type:
                    raise unwritable(self.path, err) from None

    def _transaction(self) -> Store._Tx:
        return Store._Tx(self._db, self.path)
