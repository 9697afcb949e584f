"""Resource limits: refuse work that cannot fit before allocating anything for it.

A GridMDP and its solve take memory in proportion to the states, actions and slip outcomes
(:func:`estimate_bytes`); :func:`check_memory` compares that with the memory budget
(:func:`memory_budget`: ``MAZEPLAN_MEMORY_LIMIT`` if set, else half of the memory available
now) and raises :class:`ResourceLimitError` with both numbers. The other checks here refuse a
step horizon or a trial budget that is not a positive whole number.
"""

from __future__ import annotations

import contextlib
import math
import os
import re
from pathlib import Path
from typing import Any

import numpy as np

from mazeplan.errors import MazeplanError

#: Environment variable holding the memory budget: bytes, or a number with K, M, G or T (powers of 1024).
MEMORY_LIMIT_ENV = "MAZEPLAN_MEMORY_LIMIT"
#: Budget used when the available memory cannot be read.
FALLBACK_BUDGET = 4 * 1024**3

# Bytes per unit, measured with tracemalloc over plan() (model build, compact form, reachability,
# policy iteration, path) on open and walled 150 x 150 grids, 4- and 8-connected, deterministic,
# sideways and uniform slip, then rounded up by about 20%; tests/test_limits.py checks the
# estimate stays above the measured peak and within a small factor of it.
_PER_CELL = 24  # terrain, passability, state index  [H * W]
_PER_STATE = 64  # values, policy, cells, reachability  [S]
_PER_STATE_ACTION = 40  # move targets, rewards, row pointers  [S, A]
_PER_ACTION_PAIR = 8  # outcome probabilities  [S, A, A]
_PER_OUTCOME = 96  # successor, probability and their temporaries, per (s, a, outcome)


class ResourceLimitError(MazeplanError):
    """A request that would exceed a resource limit (memory, a step horizon, a trial budget)."""


def format_bytes(n: float) -> str:
    """``n`` bytes in the largest binary unit that keeps it at or above 1.

    Example:
        >>> format_bytes(3 * 1024**3), format_bytes(512)
        ('3.0 GiB', '512 B')
    """
    for unit, size in (("TiB", 1024**4), ("GiB", 1024**3), ("MiB", 1024**2), ("KiB", 1024)):
        if n >= size:
            return f"{n / size:.1f} {unit}"
    return f"{int(n)} B"


def outcomes_per_move(connectivity: int, slip_model: str) -> int:
    """Outcomes of one action on a slippery cell: the intended move plus its deflections."""
    return 3 if slip_model == "sideways" else connectivity


def estimate_bytes(shape: tuple[int, int], connectivity: int = 4, slippery: float = 1.0,
                   slip_model: str = "sideways", passable: float = 1.0) -> int:
    """Peak memory, in bytes, of building and solving a GridMDP of this shape.

    Args:
        shape: (rows, cols) of the grid.
        connectivity: 4 or 8.
        slippery: Fraction of the passable cells where moves can slip (0 for deterministic moves).
        slip_model: ``"sideways"`` (3 outcomes per move) or ``"uniform"`` (one per direction).
        passable: Fraction of the cells that are states.

    Example:
        >>> format_bytes(estimate_bytes((1000, 1000), connectivity=8, slippery=0.0))
        '1.6 GiB'
    """
    rows, cols = (int(x) for x in shape)
    if rows < 0 or cols < 0 or connectivity not in (4, 8) or not 0 <= slippery <= 1 or not 0 <= passable <= 1:
        raise MazeplanError(f"cannot estimate memory for shape {shape}, connectivity {connectivity}, "
                            f"slippery {slippery}, passable {passable}")
    cells = rows * cols
    states = cells * passable
    outcomes = (1.0 - slippery) + slippery * outcomes_per_move(connectivity, slip_model)
    per_state = (_PER_STATE + _PER_STATE_ACTION * connectivity + _PER_ACTION_PAIR * connectivity**2
                 + _PER_OUTCOME * connectivity * outcomes)
    return int(math.ceil(_PER_CELL * cells + per_state * states))


def estimate_for(maze: Any, dynamics: Any) -> int:
    """:func:`estimate_bytes` for a :class:`~mazeplan.maze.Maze` under :class:`~mazeplan.dynamics.Dynamics`."""
    counts = np.bincount(maze.terrain.ravel(), minlength=len(maze.legend))
    passable = np.array([t.passable for t in maze.legend.terrains], dtype=bool)
    slips = dynamics.slip_by_code(maze.legend) > 0
    cells = int(counts.sum())
    states = int(counts[passable].sum())
    slippery = int(counts[passable & slips].sum())
    return estimate_bytes(maze.shape, dynamics.connectivity, slippery / states if states else 0.0,
                          dynamics.slip_model, states / cells if cells else 0.0)


def parse_bytes(text: str) -> int:
    """``"512M"``, ``"2G"``, ``"1.5GiB"``, ``"1000000"`` -> bytes; a clear error otherwise.

    Example:
        >>> parse_bytes("2G"), parse_bytes("1.5k")
        (2147483648, 1536)
    """
    match = re.fullmatch(r"\s*([0-9]*\.?[0-9]+(?:[eE][+-]?[0-9]+)?)\s*([kKmMgGtT]?)(i?[bB])?\s*", text)
    if not match:
        raise MazeplanError(f"{MEMORY_LIMIT_ENV}={text!r}: expected a number of bytes, optionally with K, M, G or T")
    value = float(match.group(1)) * 1024 ** " KMGT".index(match.group(2).upper() or " ")
    if not (math.isfinite(value) and value >= 1):
        raise MazeplanError(f"{MEMORY_LIMIT_ENV}={text!r}: the memory budget must be positive")
    return int(value)


def available_memory() -> int | None:
    """Bytes of memory available now (the tighter of the system's and the cgroup's), or None."""
    found: list[int] = []
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemAvailable:"):
                found.append(int(line.split()[1]) * 1024)
    except (OSError, ValueError, IndexError):
        pass
    try:
        limit = Path("/sys/fs/cgroup/memory.max").read_text().strip()
        if limit.isdigit():
            used = Path("/sys/fs/cgroup/memory.current").read_text().strip()
            found.append(int(limit) - int(used))
    except (OSError, ValueError):
        pass
    if not found and hasattr(os, "sysconf"):
        with contextlib.suppress(OSError, ValueError):
            found.append(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    return max(0, min(found)) if found else None


def memory_budget() -> tuple[int, str]:
    """(bytes, where it came from): ``MAZEPLAN_MEMORY_LIMIT`` if set, else half the available memory.

    Example:
        >>> import os; os.environ["MAZEPLAN_MEMORY_LIMIT"] = "1G"
        >>> memory_budget()
        (1073741824, 'MAZEPLAN_MEMORY_LIMIT')
        >>> del os.environ["MAZEPLAN_MEMORY_LIMIT"]
    """
    text = os.environ.get(MEMORY_LIMIT_ENV)
    if text is not None and text.strip():
        return parse_bytes(text), MEMORY_LIMIT_ENV
    available = available_memory()
    if available is None:
        return FALLBACK_BUDGET, "the fallback (available memory unknown)"
    return available // 2, "half the available memory"


def check_memory(maze: Any, dynamics: Any, budget: int | None = None) -> int:
    """Refuse, with the estimate and the limit, a maze whose plan would not fit; returns the estimate.

    Example:
        >>> import numpy as np
        >>> from mazeplan import Dynamics, Maze
        >>> big = Maze(np.zeros((500, 500), dtype=np.int8), (0, 0), (1, 1))
        >>> check_memory(big, Dynamics(connectivity=8), budget=2**20)  # doctest: +ELLIPSIS
        Traceback (most recent call last):
        ...
        mazeplan.limits.ResourceLimitError: maze 'maze' (500 x 500, ...) needs about 402.5 MiB to plan; ...
    """
    need = estimate_for(maze, dynamics)
    limit, origin = (budget, "given") if budget is not None else memory_budget()
    if need > limit:
        slips = dynamics.slip_by_code(maze.legend) > 0
        passable = maze.passable
        slippery = int(slips[maze.terrain][passable].sum())
        raise ResourceLimitError(
            f"maze {maze.name!r} ({maze.shape[0]} x {maze.shape[1]}, {int(passable.sum())} states, "
            f"{dynamics.connectivity}-connected, slip on {slippery} cells) needs about {format_bytes(need)} to plan; "
            f"the memory budget is {format_bytes(limit)} ({origin}); set {MEMORY_LIMIT_ENV} to change it")
    return need


#: Bytes of memory a parse takes per character of a file (the text, its lines, the grid), rounded up.
BYTES_PER_CHARACTER = 8


def check_plan_shape(name: str, shape: tuple[int, int], connectivity: int = 4, budget: int | None = None) -> None:
    """Refuse, before a maze file is read, a maze of ``shape`` whose plan would not fit the budget even if
    none of its cells were a state (the least any maze of that shape needs, :func:`estimate_bytes`).

    Example:
        >>> check_plan_shape("big.txt", (20_000, 20_000), budget=2**30)  # doctest: +ELLIPSIS
        Traceback (most recent call last):
        ...
        mazeplan.limits.ResourceLimitError: big.txt: a 20000 x 20000 maze (as its first row and its size imply) \
needs at least 8.9 GiB to plan; the memory budget is 1.0 GiB (given); ...
    """
    need = estimate_bytes(shape, connectivity, slippery=0.0, passable=0.0)
    check_bytes(f"{name}: a {shape[0]} x {shape[1]} maze (as its first row and its size imply)", "plan", need,
                budget, at_least=True)


def check_file_size(path: str | Path, size: int, budget: int | None = None) -> None:
    """Refuse a map file whose parse (:data:`BYTES_PER_CHARACTER` a character) would not fit the budget."""
    check_bytes(f"{path}: a {format_bytes(size)} map", "read", BYTES_PER_CHARACTER * size, budget)


def check_bytes(what: str, doing: str, need: float, budget: int | None = None, at_least: bool = False) -> int:
    """Refuse, naming both numbers, work that needs ``need`` bytes over the budget; returns ``need``.

    Example:
        >>> check_bytes("a 9 x 9 maze", "generate", 3 * 1024**2, budget=1024**2)
        Traceback (most recent call last):
        ...
        mazeplan.limits.ResourceLimitError: a 9 x 9 maze needs about 3.0 MiB to generate; the memory budget is \
1.0 MiB (given); set MAZEPLAN_MEMORY_LIMIT to change it
    """
    limit, origin = (budget, "given") if budget is not None else memory_budget()
    if need > limit:
        raise ResourceLimitError(f"{what} needs {'at least' if at_least else 'about'} {format_bytes(need)} to "
                                 f"{doing}; the memory budget is "
                                 f"{format_bytes(limit)} ({origin}); set {MEMORY_LIMIT_ENV} to change it")
    return int(need)


def check_grid_memory(kind: str, rows: int, cols: int, per_cell: float, budget: int | None = None) -> int:
    """Refuse, before allocating anything, a grid whose generation needs more than the memory budget.

    Example:
        >>> check_grid_memory("perfect", 100_000, 100_000, 46, budget=2**34)
        Traceback (most recent call last):
        ...
        mazeplan.limits.ResourceLimitError: perfect: a 100000 x 100000 maze needs about 428.4 GiB to generate; ...
    """
    return check_bytes(f"{kind}: a {rows} x {cols} maze", "generate", per_cell * rows * cols, budget)


def check_count(name: str, value: Any) -> int:
    """A positive whole number (a step horizon, a trial budget, a number of rollouts), or a clear error.

    Example:
        >>> check_count("horizon", 0)
        Traceback (most recent call last):
        ...
        mazeplan.limits.ResourceLimitError: horizon must be a positive whole number, got 0
    """
    ok = isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_)) and value > 0
    if not ok and isinstance(value, (float, np.floating)) and math.isfinite(value) and value == int(value):
        ok = value > 0
    if not ok:
        raise ResourceLimitError(f"{name} must be a positive whole number, got {value!r}")
    return int(value)


__all__ = ["BYTES_PER_CHARACTER", "FALLBACK_BUDGET", "MEMORY_LIMIT_ENV", "ResourceLimitError", "available_memory",
           "check_bytes", "check_count", "check_file_size", "check_grid_memory", "check_memory", "check_plan_shape",
           "estimate_bytes", "estimate_for", "format_bytes", "memory_budget", "outcomes_per_move", "parse_bytes"]
