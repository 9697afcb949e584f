"""``mazeplan study migrate``: the one reader of the store format mazeplan wrote before it used Optuna's
storage (schema 1, and schema 0 before the marker), converting such a file into a new study storage.

The old store did not keep a study's batch, planner or model apart (they are part of its key):
a converted study has them as not known until a ``tune`` with the same options resumes it.
"""

from __future__ import annotations

import json
import os
import sqlite3
from dataclasses import dataclass
from pathlib import Path

from mazeplan.tune.outcome import Outcome
from mazeplan.tune.space import DesignSpace
from mazeplan.tune.store._file import StoreError, check_store, connect
from mazeplan.tune.store.storage import StoredTrial, StudyInfo, StudyStorage


@dataclass(frozen=True)
class Migrated:
    """What a conversion wrote: studies and trials."""

    studies: int
    trials: int


def read_old(path: str) -> list[tuple[StudyInfo, list[StoredTrial]]]:
    """The studies of an old-format store with their trials, read without writing.

    Raises:
        StoreError: ``path`` is not a store of the old format (or is damaged).
    """
    if check_store(path, read_only=True, old=True) != "old":
        raise StoreError(f"{path}: already a study storage of this mazeplan (Optuna's); nothing to convert")
    db = connect(Path(path), read_only=True)
    try:
        has_hash = any(r[1] == "maze_hash" for r in db.execute("PRAGMA table_info(studies)"))
        rows = db.execute("SELECT id, key, maze, strategy, seed, space, scenario, "
                          f"{'maze_hash' if has_hash else chr(39) * 2} FROM studies ORDER BY id").fetchall()
        out = []
        for sid, key, maze, strategy, seed, space, scenario, maze_hash in rows:
            info = StudyInfo(key, maze, maze_hash, strategy, int(seed), json.loads(space), json.loads(scenario))
            trials = [StoredTrial(int(n), json.loads(d), Outcome.from_dict(json.loads(o)), bool(hit), float(sec))
                      for n, d, o, hit, sec in db.execute("SELECT number, design, outcome, cache_hit, seconds FROM "
                                                          "trials WHERE study = ? ORDER BY number", (sid,))]
            out.append((info, trials))
        return out
    except (sqlite3.DatabaseError, ValueError) as err:  # ValueError: bad JSON, a bad outcome record
        raise StoreError(f"{path}: a damaged study store ({err})") from None
    finally:
        db.close()


def migrate(old: str, new: str) -> Migrated:
    """Convert the old-format store ``old`` into the new study storage ``new`` (which must not exist),
    written beside under another name and moved into place whole; ``old`` is left as it was.

    Example:
        >>> import tempfile, os
        >>> with tempfile.TemporaryDirectory() as d:
        ...     migrate("tests/data/study/store_v1.db", os.path.join(d, "new.db"))
        Migrated(studies=3, trials=16)
    """
    if os.path.lexists(new):
        raise StoreError(f"{new}: exists; give a new file for the converted studies")
    studies = read_old(old)
    part = Path(new).with_name(f".{Path(new).name}.{os.getpid()}.part")
    try:
        with StudyStorage(str(part), hint="") as storage:
            for info, trials in studies:
                sid = storage.open_study(info, DesignSpace.from_dict(info.space))
                for t in trials:
                    storage.add_trial(sid, t.number, t.design, t.outcome, t.cache_hit, t.seconds)
        os.link(part, new)  # fails, rather than replaces, should ``new`` have appeared meanwhile
    except FileExistsError:
        raise StoreError(f"{new}: appeared while converting; give a new file for the converted studies") from None
    finally:
        part.unlink(missing_ok=True)
    return Migrated(len(studies), sum(len(t) for _, t in studies))


__all__ = ["Migrated", "migrate", "read_old"]
