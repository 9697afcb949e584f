"""Type checks of plain values users give (numbers, flags, names and weights): a clear error, never a
bool taken for a number, a string for a flag, or a list for a mapping."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from mazeplan.errors import MazeplanError


def is_number(value: Any) -> bool:
    """Whether ``value`` is a real number (Python or numpy), not a bool or a string.

    Example:
        >>> is_number(np.float32(0.5)), is_number(True), is_number("1")
        (True, False, False)
    """
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_))


def real(what: str, value: Any) -> float:
    """``value`` as a finite float, or a clear error naming ``what``.

    Example:
        >>> real("step", "1")
        Traceback (most recent call last):
        ...
        mazeplan.errors.MazeplanError: step must be a finite number, got '1' (str)
    """
    if not (is_number(value) and math.isfinite(value)):
        raise MazeplanError(f"{what} must be a finite number, got {shown(value)}")
    return float(value)


def flag(what: str, value: Any) -> bool:
    """``value`` if it is a bool (Python or numpy), else a clear error: ``"false"`` is not false.

    Example:
        >>> flag("deterministic_all", "false")
        Traceback (most recent call last):
        ...
        mazeplan.errors.MazeplanError: deterministic_all must be true or false, got 'false' (str)
    """
    if not isinstance(value, (bool, np.bool_)):
        raise MazeplanError(f"{what} must be true or false, got {shown(value)}")
    return bool(value)


def weights(what: str, value: Any) -> dict[str, float]:
    """A mapping of names to finite numbers (``{"oil": 0.3}``), or a clear error.

    Example:
        >>> weights("slip", [0.3])
        Traceback (most recent call last):
        ...
        mazeplan.errors.MazeplanError: slip must map terrain names to numbers (like {"oil": 0.3}), got [0.3] (list)
    """
    if not isinstance(value, Mapping):
        raise MazeplanError(f'{what} must map terrain names to numbers (like {{"oil": 0.3}}), got {shown(value)}')
    out = {}
    for name, v in value.items():
        if not isinstance(name, str):
            raise MazeplanError(f"{what}: terrain names must be strings, got {shown(name)}")
        out[name] = real(f"{what} for {name!r}", v)
    return out


def as_array(what: str, value: Any, dtype: type) -> np.ndarray:
    """``value`` as an array of ``dtype`` (a float, integer or bool type), or one clear line: text, ragged
    lists, complex numbers, flags where numbers are meant, fractions where whole numbers are meant and
    numbers other than 0 and 1 where flags are meant are refused, never converted.

    Example:
        >>> as_array("initial_policy", [0, 1.5], np.int64)
        Traceback (most recent call last):
        ...
        mazeplan.errors.MazeplanError: initial_policy must hold whole numbers, got [0, 1.5] (list)
    """
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError):  # ragged nesting
        raise MazeplanError(f"{what} must be an array of numbers, got {shown(value)}") from None
    kind = np.dtype(dtype).kind
    if arr.dtype.kind not in ("b" if kind == "b" else "iuf") and not (kind == "b" and arr.dtype.kind in "iu"):
        raise MazeplanError(f"{what} must hold {'true/false' if kind == 'b' else 'numbers'}, got {arr.dtype} "
                            f"values: {shown(value)}")
    if kind == "b" and arr.dtype.kind != "b" and not np.isin(arr, (0, 1)).all():
        raise MazeplanError(f"{what} must hold true/false (or 0/1), got {shown(value)}")
    if kind in "iu" and arr.dtype.kind == "f" and not (np.isfinite(arr) & (arr == np.round(arr))).all():
        raise MazeplanError(f"{what} must hold whole numbers, got {shown(value)}")
    return arr.astype(dtype)


def shown(value: Any) -> str:
    """``value`` for a one-line message: its repr on one line, cut at 40 characters, and its type."""
    text = " ".join(repr(value).split())  # one line, whatever the repr
    return f"{text if len(text) <= 40 else text[:37] + '...'} ({type(value).__name__})"
