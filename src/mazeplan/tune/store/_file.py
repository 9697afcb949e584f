"""The study storage's file: a marker and version, and checks that refuse anything else untouched.

A study storage is an SQLite file holding Optuna's RDB schema (see :mod:`mazeplan.tune.store.storage`)
whose header carries mazeplan's application id (:data:`APPLICATION_ID`, ``PRAGMA
application_id``) and schema version :data:`SCHEMA_VERSION` (``PRAGMA user_version``).
:func:`check_store` refuses, before writing anything, a file that is not SQLite, another
program's database, a storage of a newer schema, a store of the format mazeplan wrote before it
used Optuna's storage (schema 1, or the same tables without the marker: read once by ``mazeplan
study migrate``), and (for writing) a file or folder that cannot be written. Reading never
writes: the file is opened read-only and, when no writer has it open (no ``-wal`` file beside
it), as immutable, so that no side files appear either.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import sqlite3
import time
from pathlib import Path
from typing import Any

from mazeplan.errors import MazeplanError

#: ``PRAGMA application_id`` of a mazeplan study store: "MZPL" in ASCII.
APPLICATION_ID = int.from_bytes(b"MZPL", "big")
#: Schema version this mazeplan writes (``PRAGMA user_version``): 2, Optuna's RDB storage.
SCHEMA_VERSION = 2
#: Tables and columns of the store mazeplan wrote before it used Optuna's storage: without the marker
#: (schema 0), and schema 1 (``maze_hash`` added).
_LEGACY = {"studies": ["id", "key", "maze", "strategy", "seed", "space", "scenario", "created"],
           "trials": ["study", "number", "design", "outcome", "cache_hit", "strategy", "seed", "seconds", "finished"]}


class StoreError(MazeplanError):
    """A store file that cannot be used: not one, another program's, too new or too old, or not writable."""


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
#: Tables of Optuna's RDB storage that a study storage must hold.
OPTUNA_TABLES = frozenset({"studies", "trials", "version_info", "alembic_version"})
#: What to run on a store of the format before (both ends of the message name it).
MIGRATE = "mazeplan study migrate"


def _has_sqlite_header(path: Path) -> bool:
    try:
        with path.open("rb") as f:
            return f.read(16) == b"SQLite format 3\x00"
    except OSError as err:
        raise StoreError(f"{path}: cannot read ({err.strerror or err})") from None


def check_store(path: str, *, read_only: bool, hint: str = "", old: bool = False) -> str:
    """Check the file at ``path`` before it is opened; its kind: ``"ours"``, ``"old"`` (only with
    ``old``: a store of the format before, for the migration) or ``"empty"`` (only to write: a new
    or empty file). Anything else is a :class:`StoreError` and the file is left as it was; to
    write, the marker is set on a new file and the file checked writable.

    Args:
        path: The storage file.
        read_only: Whether the caller only reads.
        hint: Appended to the refusal of a file that is not a study store (``"give another --store"``
            where the command has that option).
        old: Accept a store of the format before (``mazeplan study migrate`` reads it).
    """
    p = Path(path)
    tail = f"; it was left untouched{f' ({hint})' if hint else ''}"
    if p.is_dir():
        raise StoreError(f"{path}: is a folder, not a study store")
    if not p.exists() and read_only:
        raise StoreError(f"{path}: no such study store")
    if not p.parent.is_dir():
        raise StoreError(f"{path}: the folder {p.parent} does not exist")
    if p.exists() and not p.is_file():
        raise StoreError(f"{path}: not a mazeplan study store (not a regular file: a pipe, a device or a socket)"
                         f"{tail}")
    if read_only and p.stat().st_size == 0:
        raise StoreError(f"{path}: an empty file, not a study store (nothing was written to it)")
    if p.exists() and p.stat().st_size and not _has_sqlite_header(p):
        raise StoreError(f"{path}: not a mazeplan study store (not an SQLite file: it does not start with SQLite's "
                         f"header){tail}")
    db = connect(p, read_only)
    try:
        kind = _classify_once(db, read_only, path, tail)
        if read_only or kind == "old":
            if kind == "empty":
                raise StoreError(f"{path}: an SQLite file with no tables, not a study store")
            if kind == "old" and not old:
                raise StoreError(f"{path}: a study store of the format mazeplan wrote before it used Optuna's storage;"
                                 f" it was left untouched (convert it once: {MIGRATE} {path} NEW.db)")
            return kind
        return _set_up(db, path, tail)
    finally:
        db.close()


def _classify_once(db: sqlite3.Connection, read_only: bool, path: str, tail: str) -> str:
    try:
        db.execute("BEGIN")  # one snapshot for the marker and the tables
        kind = _classify(db)
        db.execute("COMMIT")
    except sqlite3.DatabaseError as err:
        if not read_only and _cannot_write(err):
            raise unwritable(path, err) from None
        raise StoreError(f"{path}: not a mazeplan study store ({err}){tail}") from None
    return _refuse_foreign(kind, path, tail)


def _refuse_foreign(kind: str, path: str, tail: str) -> str:
    if kind.startswith("newer:"):
        raise StoreError(f"{path}: {kind[len('newer: '):]}{tail}")
    if kind.startswith("foreign:"):
        raise StoreError(f"{path}: {kind[len('foreign: '):]}, not a mazeplan study store{tail}")
    return kind


def _cannot_write(err: sqlite3.Error) -> bool:
    """Whether an SQLite error says the file or its folder cannot be written."""
    text = str(err)
    return any(k in text for k in ("readonly", "read-only", "unable to open", "disk I/O", "disk is full"))


def unwritable(path: str, err: object) -> StoreError:
    """The one-line error for a storage that cannot be written (read-only file or folder, full disk)."""
    return StoreError(f"{path}: the store cannot be written ({err}); tuning stores every trial, so give a "
                      "--store in a folder you can write")


def connect(p: Path, read_only: bool) -> sqlite3.Connection:
    """An SQLite connection to ``p`` (read-only: nothing written, immutable while no writer has it open)."""
    try:
        if not read_only:
            return sqlite3.connect(str(p), timeout=30.0, isolation_level=None)
        return sqlite3.connect(read_only_uri(p), uri=True, timeout=30.0, isolation_level=None)
    except sqlite3.Error as err:
        if not read_only and _cannot_write(err):
            raise unwritable(str(p), err) from None
        raise StoreError(f"{p}: cannot open the study store ({err})") from None


def read_only_uri(p: Path) -> str:
    """SQLite's URI that opens ``p`` read-only; immutable (no locks, no side files) when no ``-wal`` file
    says that a writer has it open."""
    wal = p.with_name(p.name + "-wal")
    mode = "mode=ro" if wal.exists() else "mode=ro&immutable=1"  # a writer in WAL mode always has the -wal file
    return f"{p.resolve().as_uri()}?{mode}"


def _classify(db: sqlite3.Connection) -> str:
    """``"ours"``, ``"old"``, ``"empty"``, ``"newer: why"`` or ``"foreign: why"``."""
    app = db.execute("PRAGMA application_id").fetchone()[0]
    version = db.execute("PRAGMA user_version").fetchone()[0]
    tables = sorted(r[0] for r in db.execute("SELECT name FROM sqlite_master WHERE type = 'table'"))
    if app == APPLICATION_ID:
        if version > SCHEMA_VERSION:
            return (f"newer: a study store of schema {version}, written by a newer mazeplan (this one reads schema "
                    f"{SCHEMA_VERSION} and converts 1)")
        return "ours" if version == SCHEMA_VERSION else "old"  # a new file's marker comes before Optuna's tables
    if app != 0:
        return f"foreign: an SQLite file of another application (application id {app:#x})"
    if not tables:
        return "empty"
    columns = {t: [r[1] for r in db.execute(f"PRAGMA table_info({t})")] for t in tables}
    if columns == _LEGACY:
        return "old"
    shown = ", ".join(tables[:5]) + (f" and {len(tables) - 5} more" if len(tables) > 5 else "")
    what = "an Optuna storage not written by mazeplan" if set(tables) >= OPTUNA_TABLES else \
        "an SQLite database of another program"
    return f"foreign: {what} (tables {shown})"


def _set_up(db: sqlite3.Connection, path: str, tail: str, patience: float = 30.0) -> str:
    """WAL mode, the marker on a new file, in one transaction; a check that the file and its folder can be written.
    Its kind as :func:`_classify` found it under the lock. Switching a new file to WAL does not wait
    for a busy lock: retried here."""
    deadline = time.monotonic() + patience
    try:
        while True:
            try:
                db.execute("PRAGMA journal_mode=WAL")
                db.execute("BEGIN IMMEDIATE")
                break
            except sqlite3.OperationalError as err:
                if "locked" not in str(err) or time.monotonic() > deadline:
                    raise
                time.sleep(0.05)
        try:
            kind = _refuse_foreign(_classify(db), path, tail)  # again, under the lock
            if kind == "old":
                raise StoreError(f"{path}: a study store of the format mazeplan wrote before it used Optuna's "
                                 f"storage; it was left untouched (convert it once: {MIGRATE} {path} NEW.db)")
            if kind == "empty":
                db.execute(f"PRAGMA application_id = {APPLICATION_ID}")
                db.execute(f"PRAGMA user_version = {SCHEMA_VERSION}")
            else:  # a store that has the marker is not written here, so that a refusal later leaves it as it was
                for target in (Path(path), Path(path).resolve().parent):
                    if not os.access(target, os.W_OK):
                        raise sqlite3.OperationalError(f"attempt to write a readonly database ({target})")
        except BaseException:
            with contextlib.suppress(sqlite3.Error):
                db.execute("ROLLBACK")
            raise
        db.execute("COMMIT")
    except sqlite3.OperationalError as err:
        if _cannot_write(err):
            raise unwritable(path, err) from None
        raise StoreError(f"{path}: cannot set up the study store ({err})") from None
    return kind


__all__ = ["APPLICATION_ID", "SCHEMA_VERSION", "StoreError", "check_store", "connect", "describe_scenario",
           "maze_digest", "read_only_uri", "unwritable"]
