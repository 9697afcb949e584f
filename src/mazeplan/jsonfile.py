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
        mazeplan.errors.MazeplanError: /nonexistent.json: cannot read the model (No such file or directory)
    """
    try:
        text = Path(path).read_text()
    except OSError as err:
        raise MazeplanError(f"{path}: cannot read {what} ({err.strerror})") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as err:
        raise MazeplanError(f"{path}, line {err.lineno}: not JSON ({err.msg})") from None
