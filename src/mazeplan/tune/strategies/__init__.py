"""Search strategies behind one ask/tell interface: ``grid``, ``random``, ``tpe``, ``ordinal``."""

from __future__ import annotations

from typing import Any

from mazeplan.errors import MazeplanError
from mazeplan.tune.strategies.base import Strategy
from mazeplan.tune.strategies.simple import GridSearch, RandomSearch
from mazeplan.tune.strategies.tpe import TPESearch

STRATEGY_NAMES = ("grid", "random", "tpe", "ordinal")


def make_strategy(name: str, **options: Any) -> Strategy:
    """A strategy by name; ``ordinal`` takes ``model=`` (default: the shipped model)."""
    if name == "grid":
        return GridSearch()
    if name == "random":
        return RandomSearch()
    if name == "tpe":
        return TPESearch()
    if name == "ordinal":
        from mazeplan.tune.strategies.ordinal import OrdinalSearch

        return OrdinalSearch(**options)
    raise MazeplanError(f"unknown strategy {name!r}; expected one of {', '.join(STRATEGY_NAMES)}")


__all__ = ["STRATEGY_NAMES", "GridSearch", "RandomSearch", "Strategy", "TPESearch", "make_strategy"]
