"""Search strategies behind one ask/tell interface, from a registry: ``grid``, ``random``, ``tpe``,
``qmc`` and ``ordinal`` (and any a user registers).

A new search strategy goes here: a :class:`Strategy` subclass (``base``: ``start``, ``ask``/``ask_batch``,
``tell``; ``check_strategy`` in :mod:`mazeplan.testing` checks one) in a module of this package, and its
name in :data:`REGISTRY`. A strategy that brings its own model lives in that model's wing and is registered
here by name: ``ordinal`` is :class:`~mazeplan.tune.ordinal.search.OrdinalSearch`, imported when first made,
so choosing ``random`` never loads the ranking model.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from typing import Any

from mazeplan.errors import MazeplanError
from mazeplan.tune.strategies.base import Strategy
from mazeplan.tune.strategies.simple import GridSearch, RandomSearch
from mazeplan.tune.strategies.tpe import QMCSearch, TPESearch

#: Strategy name -> "module:Class" (imported when first made) or a factory taking the options.
REGISTRY: dict[str, str | Callable[..., Strategy]] = {
    "grid": "mazeplan.tune.strategies.simple:GridSearch",
    "random": "mazeplan.tune.strategies.simple:RandomSearch",
    "tpe": "mazeplan.tune.strategies.tpe:TPESearch",
    "qmc": "mazeplan.tune.strategies.tpe:QMCSearch",
    "ordinal": "mazeplan.tune.ordinal.search:OrdinalSearch",
}
#: The built-in strategies' names.
STRATEGY_NAMES = tuple(REGISTRY)


def register(name: str, factory: Callable[..., Strategy]) -> None:
    """Add a strategy under ``name`` (``factory(**options)`` makes one)."""
    REGISTRY[name] = factory


def make_strategy(name: str, **options: Any) -> Strategy:
    """A strategy by name, made with ``options`` (``ordinal`` takes ``model=``, default the shipped model).

    Example:
        >>> make_strategy("random").name
        'random'
    """
    entry = REGISTRY.get(name)
    if entry is None:
        raise MazeplanError(f"unknown strategy {name!r}; expected one of {', '.join(REGISTRY)}")
    if isinstance(entry, str):
        module, _, cls = entry.partition(":")
        entry = getattr(importlib.import_module(module), cls)
    return entry(**options)  # type: ignore[operator]


__all__ = ["REGISTRY", "STRATEGY_NAMES", "GridSearch", "QMCSearch", "RandomSearch", "Strategy", "TPESearch",
           "make_strategy", "register"]
