"""The first rule's suites (``benchmarks/tuner/RULES.md``, first rule: suites chosen for difficulty), kept as data.

The benchmark now runs the drawn suites (:mod:`mazeplan.bench.tuner.drawn`). The first rule's
three recorded runs stay in ``benchmarks/results/tuner_rule1/``, and its suites in the cache
folder (``benchmarks/tuner``): ``suites.json`` (every candidate considered, with its figures and
why it was taken or dropped) and the taken mazes' tables. This module reads them back: its 16
training mazes are the development set of ``benchmarks/tuner/dev*.py``. The code that chose the
suites (``select.py``) and ran them (``benchmark.py``) was last at commit 30aba5a.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from mazeplan.bench.tuner.suites import Site, candidate
from mazeplan.bench.tuner.truth import OutcomeTable, table_path, training_maze
from mazeplan.maze import Maze
from mazeplan.tune.ordinal.model import TrainingMaze
from mazeplan.tune.space import DesignSpace

#: Suite -> (maze kinds in turn, first seed, mazes taken).
SUITES: dict[str, tuple[tuple[str, ...], int, int]] = {
    "training": (("braided",), 1000, 16),
    "test": (("braided",), 2000, 8),
    "ood": (("rooms", "multi_modal"), 3000, 4),
}


def taken(cache: Path, suite: str) -> list[dict[str, Any]]:
    """The records of the candidates ``suites.json`` lists as taken into ``suite``, with their kind and seed."""
    records = json.loads((cache / "suites.json").read_text())[suite]
    kinds, first, _ = SUITES[suite]
    return [{**rec, "kind": kinds[i % len(kinds)], "seed": first + i} for i, rec in enumerate(records)
            if rec.get("taken")]


def chosen(cache: Path, suite: str) -> list[tuple[Maze, Site]]:
    """The mazes (and sites) of ``suite``, in the order they were taken."""
    return [candidate(rec["kind"], rec["seed"]) for rec in taken(cache, suite)]


def training_data(cache: Path, space: DesignSpace, table: str = "screen") -> list[TrainingMaze]:
    """The training suite's tables as training data: the screening samples, or (``table="full"``)
    the exhaustive tables."""
    return [training_maze(m, s, OutcomeTable.load(table_path(cache, "training", m, table)), space)
            for m, s in chosen(cache, "training")]
