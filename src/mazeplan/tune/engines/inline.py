"""What every engine is, :class:`Engine` (``map`` in order, ``workers``, ``close``), and the simplest one: inline.

Every engine has ``map(fn, items) -> list`` returning results in the order of ``items``, so the
study's proposals never depend on the engine or the number of workers.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, Protocol, runtime_checkable


@runtime_checkable
class Engine(Protocol):
    """Where a study's evaluations run: ``map`` keeps the order of ``items``; ``workers`` is how many
    items it runs at once (the study splits a batch into that many chunks)."""

    name: str
    workers: int

    def map(self, fn: Callable[[Any], Any], items: Sequence[Any]) -> list[Any]:
        """``[fn(x) for x in items]``, computed wherever the engine runs work."""
        ...

    def close(self) -> None:
        """Release the workers."""
        ...


class InlineEngine:
    """Evaluate in this process, one item after another."""

    name = "inline"
    workers = 1

    def map(self, fn: Callable[[Any], Any], items: Sequence[Any]) -> list[Any]:
        """``[fn(x) for x in items]``."""
        return [fn(x) for x in items]

    def close(self) -> None:
        """Nothing to release."""
