"""The study store's file: a schema marker and version, and opening that refuses anything else untouched.

A store is an SQLite file whose header carries mazeplan's application id (:data:`APPLICATION_ID`,
``PRAGMA application_id``) and schema version (``PRAGMA user_version``). :func:`open_store`
refuses, before writing anything, a file that is not SQLite, another program's database, a store
of a newer schema, or (for writing) a file or folder that cannot be written. A store made by
mazeplan before the marker existed (the same two tables, no marker) is read as it is and
upgraded when opened for writing. Opening for reading never writes: the file is opened read-only
and, when no writer has it open (no ``-wal`` file beside it), as immutable, so that no side files
appear either.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import sqlite3
from pathlib import Path
from typing import Any

from mazeplan.errors import MazeplanError

#: ``PRAGMA application_id`` of a mazeplan study store: "MZPL" in ASCII.
APPLICATION_ID = int.from_bytes(b"MZPL", "big")
#: Schema version this mazeplan writes (``PRAGMA user_version``).
SCHEMA_VERSION = 1
SCHEMA = (
    "CREATE TABLE IF NOT EXISTS studies (id INTEGER PRIMARY KEY, key TEXT UNIQUE NOT NULL, maze TEXT NOT NULL, "
    "strategy TEXT NOT NULL, seed INTEGER NOT NULL, space TEXT NOT NULL, scenario TEXT NOT NULL, "
    "created REAL NOT NULL, maze_hash TEXT NOT NULL DEFAULT '')",
    "CREATE TABLE IF NOT EXISTS trials (study INTEGER NOT NULL REFERENCES studies(id), number INTEGER NOT NULL, "
    "design TEXT NOT NULL, outcome TEXT NOT NULL, cache_hit INTEGER NOT NULL, strategy TEXT NOT NULL, "
    "seed INTEGER NOT NULL, seconds REAL NOT NULL, finished REAL NOT NULL, PRIMARY KEY (study, number))",
)
#: Columns of the stores written before the marker (schema 0).
_LEGACY = {"studies": ["id", "key", "maze", "strategy", "seed", "space", "scenario", "created"],
           "trials": ["study", "number", "design", "outcome", "cache_hit", "strategy", "seed", "seconds", "finished"]}


class StoreError(MazeplanError):
    """A store file that cannot be used: not one, another program's, too new, or not writable."""


def maze_digest(maze: Any) -> str:
    """A short content hash of a maze (terrain, legend, start, goal), to tell apart mazes that share a name.

    Example:
        >>> from mazeplan import parse_text
        >>> maze_digest(parse_text("S.G")) == maze_digest(parse_text("S.G")) != maze_digest(parse_text("SG."))
        True
    """
    h = hashlib.sha1(maze.terrain.tobytes())
    h.update(json.dumps([list(maze.terrain.shape), list(maze.start), list(maze.goal),
                         [t.__dict__ for t in maze.legend.terrains]], sort_keys=True, default=str).encode())
    return h.hexdigest()[:12]


def describe_scenario(data: dict[str, Any]) -> str:
    """One line for a stored scenario (the ``--scenario`` JSON of its true world).

    Example:
        >>> describe_scenario({"true_dynamics": {"connectivity": 4, "slip": {"oil": 0.3}}, "horizon": 60,
        ...                    "reference": {"step": -1.0, "goal": 0.0, "wall_bump": -2.0, "penalty": {}}})
        'true world 4-connected, slip oil=0.3; reference step -1, goal 0, wall -2; horizon 60'
    """
    def part(d: object, key: str) -> dict[str, Any]:
        value = d.get(key) if isinstance(d, dict) else None
        return value if isinstance(value, dict) else {}

    def num(x: object) -> str:
        return f"{x:g}" if isinstance(x, (int, float)) and not isinstance(x, bool) else "?"

    dyn, ref = part(data, "true_dynamics"), part(data, "reference")
    slip = ", ".join(f"{k}={num(v)}" for k, v in part(dyn, "slip").items()) or "none"
    penalty = "".join(f", {k} {num(v)}" for k, v in part(ref, "penalty").items())
    horizon = data.get("horizon") if isinstance(data, dict) else None
    return (f"true world {num(dyn.get('connectivity'))}-connected, slip {slip}; reference step {num(ref.get('step'))}"
            f", goal {num(ref.get('goal'))}, wall {num(ref.get('wall_bump'))}{penalty}; horizon "
            f"{'default' if horizon is None else num(horizon)}")

def _has_sqlite_header(path: Path) -> bool:
    try:
        with path.open("rb") as f:
            return f.read(16) == b"SQLite format 3\x00"
    except OSError as err:
        raise StoreError(f"{path}: cannot read ({err.strerror or err})") from None


def open_store(path: str, *, create: bool, read_only: bool) -> sqlite3.Connection:
    """A connection to the store at ``path``, checked; for writing, with the schema in place.

    Args:
        path: The store file.
        create: Whether a missing file may be created (only when not ``read_only``).
        read_only: Open for reading only; nothing is written, not even side files.
    """
    p = Path(path)
    if p.is_dir():
        raise StoreError(f"{path}: is a folder, not a study store")
    if not p.exists() and (read_only or not create):
        raise StoreError(f"{path}: no such study store")
    if not p.parent.is_dir():
        raise StoreError(f"{path}: the folder {p.parent} does not exist")
    if p.exists() and not p.is_file():
        raise StoreError(f"{path}: not a mazeplan study store (not a regular file: a pipe, a device or a socket); "
                         "give a file name for --store")
    if read_only and p.stat().st_size == 0:
        raise StoreError(f"{path}: an empty file, not a study store (nothing was written to it)")
    if p.exists() and p.stat().st_size and not _has_sqlite_header(p):
        raise StoreError(f"{path}: not a mazeplan study store (not an SQLite file: it does not start with SQLite's "
                         "header); it was left untouched (give another --store)")
    db = _connect(p, read_only)
    try:
        db.execute("BEGIN")  # one snapshot for the marker and the tables
        kind = _classify(db)
        db.execute("COMMIT")
    except sqlite3.DatabaseError as err:
        db.close()
        if not read_only and _cannot_write(err):
            raise unwritable(path, err) from None
        raise StoreError(f"{path}: not a mazeplan study store ({err})") from None
    if kind.startswith("foreign"):
        db.close()
        raise StoreError(f"{path}: {kind[len('foreign: '):]}, not a mazeplan study store; it was left untouched "
                         "(give another --store)")
    if read_only:
        if kind == "empty":
            db.close()
            raise StoreError(f"{path}: an SQLite file with no tables, not a study store")
        return db
    try:
        kind = _set_up(db)
    except sqlite3.OperationalError as err:
        db.close()
        if not _cannot_write(err):
            raise StoreError(f"{path}: cannot set up the study store ({err})") from None
        raise unwritable(path, err) from None
    if kind.startswith("foreign"):  # another process made it something else meanwhile
        db.close()
        raise StoreError(f"{path}: {kind[len('foreign: '):]}, not a mazeplan study store; it was left untouched")
    return db


def _cannot_write(err: sqlite3.Error) -> bool:
    """Whether an SQLite error says the file or its folder cannot be written."""
    text = str(err)
    return any(k in text for k in ("readonly", "read-only", "unable to open", "disk I/O", "disk is full"))


def unwritable(path: str, err: sqlite3.Error) -> StoreError:
    """The one-line error for a store that cannot be written (read-only file or folder, full disk)."""
    return StoreError(f"{path}: the store cannot be written ({err}); tuning stores every trial, so give a --store "
                      "in a folder you can write")


def _connect(p: Path, read_only: bool) -> sqlite3.Connection:
    try:
        if not read_only:
            return sqlite3.connect(str(p), timeout=30.0, isolation_level=None)
        wal = p.with_name(p.name + "-wal")
        mode = "mode=ro" if wal.exists() else "mode=ro&immutable=1"  # a writer in WAL mode always has the -wal file
        return sqlite3.connect(f"{p.resolve().as_uri()}?{mode}", uri=True, timeout=30.0, isolation_level=None)
    except sqlite3.Error as err:
        if not read_only and _cannot_write(err):
            raise unwritable(str(p), err) from None
        raise StoreError(f"{p}: cannot open the study store ({err})") from None


def _classify(db: sqlite3.Connection) -> str:
    """``"ours"``, ``"legacy"``, ``"empty"`` or ``"foreign: why"``."""
    app = db.execute("PRAGMA application_id").fetchone()[0]
    version = db.execute("PRAGMA user_version").fetchone()[0]
    tables = sorted(r[0] for r in db.execute("SELECT name FROM sqlite_master WHERE type = 'table'"))
    if app == APPLICATION_ID:
        if version > SCHEMA_VERSION:
            return f"foreign: a store of schema {version}, written by a newer mazeplan (this one reads up to " \
                   f"{SCHEMA_VERSION})"
        return "ours"
    if app != 0:
        return f"foreign: an SQLite file of another application (application id {app:#x})"
    if not tables:
        return "empty"
    columns = {t: [r[1] for r in db.execute(f"PRAGMA table_info({t})")] for t in tables}
    if columns == _LEGACY:
        return "legacy"
    shown = ", ".join(tables[:5]) + (f" and {len(tables) - 5} more" if len(tables) > 5 else "")
    return f"foreign: an SQLite database of another program (tables {shown})"


def _set_up(db: sqlite3.Connection, patience: float = 30.0) -> str:
    """WAL mode, then the schema and the marker in one transaction (for a store that has them, a
    check that it can be written); the file's kind as :func:`_classify` found it under the lock.
    Switching a new file to WAL does not wait for a busy lock: retried here."""
    import time

    deadline = time.monotonic() + patience
    while True:
        try:
            db.execute("PRAGMA journal_mode=WAL")
            db.execute("PRAGMA synchronous=NORMAL")
            db.execute("BEGIN IMMEDIATE")
            break
        except sqlite3.OperationalError as err:
            if "locked" not in str(err) or time.monotonic() > deadline:
                raise
            time.sleep(0.05)
    try:
        kind = _classify(db)  # again, under the lock: another process may have set the store up meanwhile
        if kind.startswith("foreign"):
            db.execute("ROLLBACK")
            return kind
        if kind == "legacy":
            db.execute("ALTER TABLE studies ADD COLUMN maze_hash TEXT NOT NULL DEFAULT ''")
        for statement in SCHEMA:
            db.execute(statement)
        db.execute(f"PRAGMA application_id = {APPLICATION_ID}")
        db.execute(f"PRAGMA user_version = {SCHEMA_VERSION}")
    except BaseException:
        with contextlib.suppress(sqlite3.Error):
            db.execute("ROLLBACK")
        raise
    db.execute("COMMIT")
    return kind


__all__ = ["APPLICATION_ID", "SCHEMA", "SCHEMA_VERSION", "StoreError", "describe_scenario", "maze_digest", "open_store",
           "unwritable"]
