"""A report folder is one unit: one writer at a time, written beside and moved in whole.

:func:`report_folder` holds a lock beside the folder (``.NAME.lock``, an ``flock``: a second
writer is refused at once, and a writer that dies releases it), writes into a sibling staging
folder (``.NAME.staging-*``) and, when the report is complete, moves it in: the earlier report is
renamed aside and removed only after the new one is in place. A folder that also holds files that
are not a report's (``--force``) keeps them: only the report's own entries are replaced.
:func:`earlier_sections` reads the sections of the report already there, so that a run of some
experiments (``--only``) keeps the others.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from mazeplan.errors import MazeplanError

#: What a report consists of; nothing else in its folder is touched.
REPORT_ENTRIES = ("report.html", "report.md", "figures", "data")


@contextlib.contextmanager
def report_folder(out: Path) -> Iterator[Path]:
    """Lock ``out`` (its parent made if missing), yield a fresh staging folder beside it; on a normal exit move
    the staged report into ``out`` (on an exception the staging folder is removed and ``out`` is left as it was).

    Example:
        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as tmp:
        ...     with report_folder(Path(tmp) / "r") as stage:
        ...         _ = (stage / "report.md").write_text("# r")
        ...     sorted(p.name for p in (Path(tmp) / "r").iterdir())
        ['report.md']
    """
    parent = out.parent
    parent.mkdir(parents=True, exist_ok=True)
    lock = parent / f".{out.name}.lock"
    fd = os.open(lock, os.O_CREAT | os.O_RDWR, 0o644)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise MazeplanError(f"--out {out}: another mazeplan paper is writing this report now (it holds {lock}); "
                                "wait for it to finish or give another --out") from None
        stage = Path(tempfile.mkdtemp(prefix=f".{out.name}.staging-", dir=parent))
        try:
            yield stage
            _move_in(stage, out)
        finally:
            shutil.rmtree(stage, ignore_errors=True)
    finally:
        os.close(fd)


def _move_in(stage: Path, out: Path) -> None:
    """Replace the report in ``out`` by the staged one: the whole folder when ``out`` holds nothing but a
    report, else entry by entry (the folder's other files stay)."""
    aside = Path(tempfile.mkdtemp(prefix=f".{out.name}.old-", dir=out.parent))
    try:
        if not out.exists() or all(p.name in REPORT_ENTRIES for p in out.iterdir()):
            if out.exists():
                os.replace(out, aside / "report")
            os.replace(stage, out)
            return
        for name in REPORT_ENTRIES:
            if (out / name).exists():
                os.replace(out / name, aside / name)
            if (stage / name).exists():
                os.replace(stage / name, out / name)
    finally:
        shutil.rmtree(aside, ignore_errors=True)


def earlier_sections(out: Path) -> dict[str, dict[str, Any]]:
    """The sections of the report already in ``out`` that can be kept (their JSON records their text, tables
    and figures), by key, each with ``meta``: the earlier run's ``data/meta.json``; empty when there is none."""
    data = out / "data"
    try:
        meta = json.loads((data / "meta.json").read_text())
        keys = meta.get("sections") or []
        found = {k: json.loads((data / f"{k}.json").read_text()) for k in keys if (data / f"{k}.json").is_file()}
    except (OSError, ValueError):
        return {}
    return {k: {**v, "meta": meta} for k, v in found.items() if "text" in v and "tables" in v}
