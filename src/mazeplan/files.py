"""Files: reading one with clear errors, splitting lines as an editor does, and writing outputs whole (atomically)."""

from __future__ import annotations

import contextlib
import os
import re
import tempfile
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path

from mazeplan.errors import FormatError, MazeplanError
from mazeplan.limits import check_file_size, memory_budget

_NEWLINE = re.compile(r"\r\n|\r|\n")
#: Most terrain types one file may declare (codes must fit the grid's int16).
MAX_TERRAIN = 1000


def split_lines(text: str) -> list[str]:
    """Lines as an editor numbers them: split at ``\\n``, ``\\r\\n`` and ``\\r`` only (not at the other
    characters :meth:`str.splitlines` breaks on, so that reported line numbers match the file).

    Example:
        >>> split_lines("a\\r\\nb\\x0cc\\n")
        ['a', 'b\\x0cc']
    """
    lines = _NEWLINE.split(text)
    if lines and lines[-1] == "":
        lines.pop()
    return lines


def without_bom(text: str) -> str:
    """``text`` without a leading byte-order mark (editors on Windows write one; JSON and YAML parsers refuse it).

    Example:
        >>> without_bom("\\ufeff{}")
        '{}'
    """
    return text[1:] if text.startswith("\ufeff") else text


def read_text(path: str | Path) -> str:
    """The text of a UTF-8 file, without a byte-order mark; a missing, unreadable, too large or non-UTF-8
    file is a clear error."""
    p = Path(path)
    try:
        check_file_size(p, p.stat().st_size)  # refuse before reading what cannot be parsed in memory
        with p.open(encoding="utf-8", newline="") as f:  # keep '\r' so line numbers are the file's
            return without_bom(f.read())
    except FileNotFoundError:
        raise MazeplanError(f"{p}: no such file") from None
    except UnicodeDecodeError as err:
        raise FormatError(f"not a UTF-8 text file (byte {err.start})", str(p)) from None
    except OSError as err:
        raise MazeplanError(f"{p}: cannot read ({err.strerror or err})") from None


def read_stdin() -> str:
    """Standard input's text, without a byte-order mark; more than the memory budget allows is a clear error."""
    import sys

    limit = memory_budget()[0] // 8
    body = without_bom(sys.stdin.read(limit + 1))
    if len(body) > limit:
        check_file_size("<stdin>", len(body))
    return body


def check_writable(path: str | Path, what: str, suffixes: Sequence[str] | None = None) -> Path:
    """``path`` if a file can be written there (checked before any work), else a clear error.

    Args:
        path: The file to write.
        what: How the user named it, for the message (``"-o"``, ``"--plot"``).
        suffixes: The suffixes accepted (lower case), or None for any.

    Example:
        >>> check_writable("/no/such/folder/x.txt", "-o")
        Traceback (most recent call last):
        ...
        mazeplan.errors.MazeplanError: -o /no/such/folder/x.txt: the folder /no/such/folder does not exist
    """
    p = Path(path)
    if p.is_dir():
        raise MazeplanError(f"{what} {p}: is a folder; give a file name")
    if suffixes is not None and p.suffix.lower() not in suffixes:
        raise MazeplanError(f"{what} {p}: expected a {' or '.join(suffixes)} file name, got "
                            f"{repr(p.suffix) if p.suffix else 'no suffix'}")
    if not p.parent.is_dir():
        raise MazeplanError(f"{what} {p}: the folder {p.parent} does not exist")
    if not os.access(p.parent, os.W_OK | os.X_OK) or (p.exists() and not os.access(p, os.W_OK)):
        raise MazeplanError(f"{what} {p}: cannot be written (permission denied)")
    return p


def check_output(path: str | Path, what: str, kind: str, is_kind: Callable[[Path], bool], *,
                 inputs: Iterable[str | Path | None] = (), siblings: Sequence[Path] = (),
                 sibling_kind: tuple[str, Callable[[Path], bool]] | None = None, force: bool = False,
                 suffixes: Sequence[str] | None = None) -> Path:
    """The one rule for a command's output files, checked before any work (see :func:`check_writable`):

    - an output (``path`` or one of the ``siblings`` written with it) is never one of the command's
      ``inputs`` (the same file under any name: symbolic links and hard links included);
    - an existing regular file that is not this command's kind of output (``is_kind`` reads its content)
      is kept, unless ``force``; a pipe or a device is written to, never replaced.

    Write the outputs with :func:`write_atomic`.

    Args:
        path: The output file.
        what: How the user named it (``"-o"``, ``"--path-out"``), for the message.
        kind: The kind of file the command writes, in words (``"a path"``), for the message.
        is_kind: Whether an existing file holds that kind of output (a sibling: is an image of a map).
        inputs: The files the command reads (None entries are skipped).
        siblings: Files written beside ``path`` (a ROS map's image and terrain layer).
        sibling_kind: Their kind in words and its test (default: ``kind`` and ``is_kind``).
        force: Replace an existing file of another kind.
        suffixes: The suffixes accepted for ``path`` (lower case), or None for any.

    Example:
        >>> import tempfile, pathlib
        >>> notes = pathlib.Path(tempfile.mkdtemp()) / "notes.json"; _ = notes.write_text("{}")
        >>> check_output(notes, "-o", "a model", lambda p: False)  # doctest: +ELLIPSIS
        Traceback (most recent call last):
        ...
        mazeplan.errors.MazeplanError: -o .../notes.json: the file exists and is not a model; --force overwrites it
    """
    p = check_writable(path, what, suffixes)
    read = [Path(i) for i in inputs if i is not None and str(i) != "-"]
    for out in (p, *siblings):
        name, test = (kind, is_kind) if out == p or sibling_kind is None else sibling_kind
        which = "the file" if out == p else f"{out}, written beside it,"
        for source in read:
            if _same_file(out, source):
                raise MazeplanError(f"{what} {p}: {which} is an input of this command ({source}); write to "
                                    "another file")
        if out.is_file() and not force and not _holds(test, out):
            raise MazeplanError(f"{what} {p}: {which} exists and is not {name}; --force overwrites it")
    return p


def _same_file(a: Path, b: Path) -> bool:
    try:
        return a.resolve() == b.resolve() or (a.exists() and b.exists() and os.path.samefile(a, b))
    except (OSError, RuntimeError):  # a symlink loop, a file gone meanwhile
        return False


def _holds(is_kind: Callable[[Path], bool], path: Path) -> bool:
    try:
        return bool(is_kind(path))
    except (OSError, ValueError):  # unreadable or unparsable: not this command's output
        return False


def write_atomic(path: str | Path, data: str | bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file beside it, renamed over it: an error (a full
    disk, a read-only folder, a kill) leaves the old file, or none, never half a file. A path that is
    not a regular file (``/dev/stdout``, a pipe, a device) is written to as it is, never replaced;
    a symbolic link is followed."""
    p = Path(path)
    if p.exists() and not p.is_file():
        try:
            with p.open("wb") as f:
                f.write(data.encode() if isinstance(data, str) else data)
        except OSError as err:
            raise MazeplanError(f"{p}: cannot write ({err.strerror or err})") from None
        return
    p = p.resolve() if p.is_symlink() else p
    tmp = None
    try:
        fd, tmp = tempfile.mkstemp(dir=p.parent, prefix=f".{p.name}.", suffix=".part")
        with os.fdopen(fd, "wb") as f:
            f.write(data.encode() if isinstance(data, str) else data)
        os.chmod(tmp, p.stat().st_mode & 0o7777 if p.exists() else 0o644)
        os.replace(tmp, p)
    except OSError as err:
        if tmp is not None:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
        raise MazeplanError(f"{p}: cannot write ({err.strerror or err})") from None
