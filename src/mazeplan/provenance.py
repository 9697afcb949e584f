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


def _git(*args: str, stdin: str | None = None) -> str | None:
    where = Path(__file__).resolve().parent
    try:
        run = subprocess.run(["git", "-C", str(where), *args], capture_output=True, text=True, timeout=30,
                             input=stdin)
    except (OSError, subprocess.SubprocessError):
        return None
    return run.stdout.strip() if run.returncode == 0 else None


def source_tree() -> str:
    """The git tree hash of the committed ``src/`` folder this runs from (``unknown`` outside a checkout).

    A tree hash survives a rebase or a merge that leaves ``src/`` as it was, where a commit hash does
    not: :func:`commit_on_main` finds the commit of main that holds it.

    Example:
        >>> t = source_tree()
        >>> t == "unknown" or len(t) == 40
        True
    """
    return _git("rev-parse", "HEAD:src") or "unknown"


def commit_on_main(tree: str, branch: str = "main") -> str | None:
    """The oldest commit of ``branch`` whose ``src/`` tree is ``tree`` (10 hex digits), None when there is none.

    Example:
        >>> commit_on_main("0" * 40) is None
        True
    """
    commits = _git("rev-list", "--reverse", branch, "--", ":(top)src")
    if not commits:
        return None
    trees = _git("cat-file", "--batch-check=%(objectname)", stdin="".join(f"{c}:src\n" for c in commits.split()))
    for commit, t in zip(commits.split(), (trees or "").split("\n")):
        if t.strip() == tree:
            return commit[:10]
    return None


def commit_exists(commit: str) -> bool:
    """Whether ``commit`` (a hash, full or short) names a commit of this repository.

    Example:
        >>> commit_exists("0000000000")
        False
    """
    return _git("rev-parse", "--verify", "--quiet", f"{commit.split('+')[0]}^{{commit}}") is not None


def landed_on_main(path: Path, branch: str = "main") -> str | None:
    """The latest commit of ``branch`` that changed the file ``path`` (10 hex digits): where a recorded result
    landed, a commit a reader can check out. None outside a checkout or when ``branch`` never had the file.

    Example:
        >>> landed_on_main(Path("no-such-file")) is None
        True
    """
    found = _git("log", "-1", "--format=%H", branch, "--", str(Path(path).resolve()))
    return found[:10] if found else None
