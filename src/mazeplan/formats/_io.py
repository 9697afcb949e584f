"""What every parser shares: reading a file with clear errors, and splitting lines as an editor does."""

from __future__ import annotations

import re
from pathlib import Path

from mazeplan.errors import FormatError, MazeplanError
from mazeplan.limits import check_file_size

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


def read_text(path: str | Path) -> str:
    """The text of a UTF-8 file; a missing, unreadable, too large or non-UTF-8 file is a clear error."""
    p = Path(path)
    try:
        check_file_size(p, p.stat().st_size)  # refuse before reading what cannot be parsed in memory
        with p.open(encoding="utf-8", newline="") as f:  # keep '\r' so line numbers are the file's
            return f.read()
    except FileNotFoundError:
        raise MazeplanError(f"{p}: no such file") from None
    except UnicodeDecodeError as err:
        raise FormatError(f"not a UTF-8 text file (byte {err.start})", str(p)) from None
    except OSError as err:
        raise MazeplanError(f"{p}: cannot read ({err.strerror or err})") from None
