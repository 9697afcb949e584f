"""Exhaustive (ground-truth) and sampled evaluation tables, cached as gzipped JSON.

A table holds one maze's outcome for each evaluated point of the default space, as columns.
"""

from __future__ import annotations

import gzip
import json
import time
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from mazeplan.errors import MazeplanError
from mazeplan.maze import Maze
from mazeplan.tune.outcome import Outcome
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import DesignSpace, Point
from mazeplan.tune.study import PointEvaluator

_COLUMNS = ("success_probability", "expected_true_return", "expected_steps", "path_steps", "iterations", "sweeps",
            "seconds", "eval_seconds")


@dataclass
class Table:
    """Outcomes of ``indices`` (points of ``space`` by :meth:`DesignSpace.point_at`) on one maze."""

    maze: str
    indices: np.ndarray  # [N] int64
    columns: dict[str, np.ndarray]  # name -> [N]
    seconds: float

    def outcome(self, row: int) -> Outcome:
        """The outcome of row ``row``."""
        c = self.columns
        return Outcome(float(c["success_probability"][row]), float(c["expected_true_return"][row]),
                       float(c["expected_steps"][row]), {}, int(c["path_steps"][row]), True,
                       int(c["iterations"][row]), int(c["sweeps"][row]), float(c["seconds"][row]))

    def outcomes(self) -> list[Outcome]:
        """Every row's outcome."""
        return [self.outcome(i) for i in range(len(self.indices))]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {"maze": self.maze, "indices": self.indices.tolist(), "seconds": self.seconds,
                "columns": {k: [float(f"{x:.10g}") for x in v] for k, v in self.columns.items()}}

    def save(self, path: Path) -> None:
        """Write gzipped JSON."""
        path.parent.mkdir(parents=True, exist_ok=True)
        with gzip.open(path, "wt") as f:
            json.dump(self.to_dict(), f)

    @classmethod
    def load(cls, path: Path) -> Table:
        """Read gzipped JSON."""
        try:
            with gzip.open(path, "rt") as f:
                d = json.load(f)
            return cls(d["maze"], np.asarray(d["indices"], np.int64),
                       {k: np.asarray(v, float) for k, v in d["columns"].items()}, float(d["seconds"]))
        except (OSError, KeyError, json.JSONDecodeError) as err:
            raise MazeplanError(f"{path}: broken evaluation table ({err})") from None


def _evaluate_rows(job: tuple[Scenario, DesignSpace, Sequence[int]]) -> list[list[float]]:
    scenario, space, indices = job
    ev = PointEvaluator(scenario, space)
    rows = []
    for i in indices:
        t0 = time.perf_counter()
        o = ev(space.point_at(int(i)))
        dt = time.perf_counter() - t0
        rows.append([o.success_probability, o.expected_true_return, o.expected_steps, o.path_steps, o.iterations,
                     o.sweeps, o.seconds, dt])
    return rows


def evaluate_table(maze: Maze, space: DesignSpace, indices: Sequence[int] | None = None, workers: int = 1,
                   scenario: Scenario | None = None) -> Table:
    """Evaluate ``indices`` (default: every point) of ``space`` on ``maze`` in the default true world."""
    sc = scenario or Scenario.default(maze)
    idx = np.arange(space.size) if indices is None else np.asarray(indices, np.int64)
    t0 = time.perf_counter()
    chunks = [idx[i::max(1, workers)] for i in range(max(1, workers))]
    if workers <= 1:
        parts = [_evaluate_rows((sc, space, idx.tolist()))]
    else:
        with ProcessPoolExecutor(workers) as pool:
            parts = list(pool.map(_evaluate_rows, [(sc, space, c.tolist()) for c in chunks]))
    rows = np.zeros((idx.size, len(_COLUMNS)))
    order = np.concatenate(chunks) if workers > 1 else idx
    rows_list = np.vstack([np.asarray(p) for p in parts])
    pos = {int(v): k for k, v in enumerate(idx)}
    for r, i in zip(rows_list, order):
        rows[pos[int(i)]] = r
    return Table(maze.name, idx, {c: rows[:, k] for k, c in enumerate(_COLUMNS)}, time.perf_counter() - t0)


@dataclass(frozen=True, eq=False)
class LookupEvaluator:
    """Answers a point from a table instead of planning (the benchmark's evaluator)."""

    table: Table
    space: DesignSpace

    def __post_init__(self) -> None:
        object.__setattr__(self, "_row", {int(i): r for r, i in enumerate(self.table.indices)})

    def __call__(self, point: Point) -> Outcome:
        row = self._row.get(self.space.index_of(point))  # type: ignore[attr-defined]
        if row is None:
            raise MazeplanError(f"point {point} is not in the table of {self.table.maze}")
        return self.table.outcome(row)

    def eval_seconds(self, point: Point) -> float:
        """What evaluating the point really took when the table was made."""
        return float(self.table.columns["eval_seconds"][self._row[self.space.index_of(point)]])  # type: ignore
