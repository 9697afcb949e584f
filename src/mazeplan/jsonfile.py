"""Reading a JSON file with errors that name the file, the line and what it was for."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from mazeplan.errors import MazeplanError


def read_json(path: str | Path, what: str) -> Any:
    """The parsed content of ``path``; ``what`` (e.g. ``"the model"``) goes into the error message.

    Example:
        >>> read_json("/nonexistent.json", "the model")
        Traceback (most recent call last):
        ...
        mazeplan.errors.MazeplanError: cannot read the model: /nonexistent.json: no such file
    """
    from mazeplan.files import read_text

    p = Path(path)
    if p.is_dir():
        raise MazeplanError(f"{path}: cannot read {what} (is a folder)")
    try:
        text = read_text(p)
    except MazeplanError as err:
        raise MazeplanError(f"cannot read {what}: {err}") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as err:
        raise MazeplanError(f"{path}, line {err.lineno}: not JSON ({err.msg})") from None
    except (ValueError, RecursionError) as err:  # an integer too long to convert, nesting too deep
        raise MazeplanError(f"{path}: not JSON mazeplan can read ({type(err).__name__}: {err})") from None
