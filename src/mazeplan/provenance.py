"""Where a recorded number comes from: the git commit of the source that produced it."""

from __future__ import annotations

import subprocess
from pathlib import Path


def source_commit() -> str:
    """The git commit of the mazeplan source this runs from, ``+dirty`` when tracked files have
    uncommitted changes, or ``unknown`` outside a git checkout (an installed wheel).

    Example:
        >>> c = source_commit()
        >>> c == "unknown" or len(c.split("+")[0]) == 10
        True
    """
    where = Path(__file__).resolve().parent
    try:
        head = subprocess.run(["git", "-C", str(where), "rev-parse", "--short=10", "HEAD"], capture_output=True,
                              text=True, timeout=10)
        dirty = subprocess.run(["git", "-C", str(where), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    if head.returncode != 0:
        return "unknown"
    return head.stdout.strip() + ("+dirty" if dirty.stdout.strip() else "")
