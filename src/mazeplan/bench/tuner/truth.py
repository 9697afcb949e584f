"""Ground truth of the tuner benchmark: the outcome of design points on a scenario, as a table
cached as gzipped JSON, and an evaluator that answers from it.

Points are evaluated as a study evaluates a batch (:meth:`~mazeplan.tune.scenario.Scenario.evaluate_many`):
grouped by the dynamics the planner assumes, in chunks of :data:`CHUNK` that share one model.
Each point's ``cost`` is its chunk's process time (one core: planning, greedy path and the exact
judgement in the true world) divided by the chunk's size, so the benchmark can charge a study
for the batches it evaluates.
"""

from __future__ import annotations

import gzip
import json
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from mazeplan._kernels import expecting
from mazeplan.errors import MazeplanError
from mazeplan.tune.outcome import Outcome
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import DesignSpace, Point

#: Points evaluated together (the study's default batch).
CHUNK = 8
_COLUMNS = ("success_probability", "expected_true_return", "expected_steps", "path_steps", "iterations", "sweeps",
            "seconds", "cost")


@dataclass
class Table:
    """Outcomes of ``indices`` (points of a space by :meth:`DesignSpace.point_at`) on one maze.

    Attributes:
        maze: The maze's name.
        indices: Point indices.  # [N] int64
        columns: Outcome fields and ``cost`` (one-core seconds per point) by name.  # name -> [N]
        seconds: One-core (process) seconds the table took.
    """

    maze: str
    indices: np.ndarray
    columns: dict[str, np.ndarray]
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


def evaluate_table(scenario: Scenario, space: DesignSpace, indices: Sequence[int] | None = None,
                   progress: bool = False) -> Table:
    """Evaluate ``indices`` (default: every point) of ``space`` on ``scenario``, :data:`CHUNK` at a time."""
    from tqdm import tqdm

    idx = np.arange(space.size) if indices is None else np.asarray(indices, np.int64)
    designs = [space.to_design(space.point_at(int(i))) for i in idx]
    groups: dict[Any, list[int]] = {}
    for row, d in enumerate(designs):
        groups.setdefault(d.dynamics, []).append(row)
    rows = np.zeros((idx.size, len(_COLUMNS)))
    t0 = time.process_time()
    with (tqdm(total=idx.size, disable=not progress, desc=scenario.maze.name, unit="point", leave=False) as bar,
          expecting(idx.size)):
        for members in groups.values():
            for k in range(0, len(members), CHUNK):
                part = members[k:k + CHUNK]
                c0 = time.process_time()
                outs = scenario.evaluate_many([designs[r] for r in part])
                cost = (time.process_time() - c0) / len(part)
                for r, o in zip(part, outs):
                    rows[r] = [o.success_probability, o.expected_true_return, o.expected_steps, o.path_steps,
                               o.iterations, o.sweeps, o.seconds, cost]
                bar.update(len(part))
    return Table(scenario.maze.name, idx, {c: rows[:, k] for k, c in enumerate(_COLUMNS)}, time.process_time() - t0)


@dataclass(frozen=True, eq=False)
class LookupEvaluator:
    """Answers points from a table instead of planning (the benchmark's evaluator)."""

    table: Table
    space: DesignSpace

    def __post_init__(self) -> None:
        object.__setattr__(self, "_row", {int(i): r for r, i in enumerate(self.table.indices)})

    def _lookup(self, point: Point) -> int:
        row = self._row.get(self.space.index_of(point))  # type: ignore[attr-defined]
        if row is None:
            raise MazeplanError(f"point {point} is not in the table of {self.table.maze}")
        return int(row)

    def __call__(self, point: Point) -> Outcome:
        return self.table.outcome(self._lookup(point))

    def cost(self, point: Point) -> float:
        """What evaluating the point cost (one-core seconds, in a batch of :data:`CHUNK`) when the table was made."""
        return float(self.table.columns["cost"][self._lookup(point)])
