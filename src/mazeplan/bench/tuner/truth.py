"""Ground truth of the tuner benchmark: the outcome of design points on a scenario, as a table
cached as gzipped JSON (``<cache>/<suite>/<maze>.<screen|full>.json.gz``), its difficulty
figures, and an evaluator that answers from it.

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
from mazeplan.bench.tuner.suites import Site
from mazeplan.errors import MazeplanError
from mazeplan.maze import Maze
from mazeplan.tune.ordinal.model import TrainingMaze
from mazeplan.tune.outcome import Outcome, best_outcome, within
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import DesignSpace, Point

#: Points evaluated together (the study's default batch).
CHUNK = 8
_COLUMNS = ("success_probability", "expected_true_return", "expected_steps", "path_steps", "iterations", "sweeps",
            "seconds", "cost")


@dataclass
class OutcomeTable:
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
    def load(cls, path: Path) -> OutcomeTable:
        """Read gzipped JSON."""
        try:
            with gzip.open(path, "rt") as f:
                d = json.load(f)
            return cls(d["maze"], np.asarray(d["indices"], np.int64),
                       {k: np.asarray(v, float) for k, v in d["columns"].items()}, float(d["seconds"]))
        except (OSError, KeyError, json.JSONDecodeError) as err:
            raise MazeplanError(f"{path}: broken evaluation table ({err})") from None


def evaluate_table(scenario: Scenario, space: DesignSpace, indices: Sequence[int] | None = None,
                   progress: bool = False) -> OutcomeTable:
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
    return OutcomeTable(scenario.maze.name, idx, {c: rows[:, k] for k, c in enumerate(_COLUMNS)},
                        time.process_time() - t0)


def screen_indices(space: DesignSpace) -> np.ndarray:
    """The screening sample: a fixed random eighth of the space, sorted.  # [N / 8] int64"""
    return np.sort(np.random.default_rng(7).choice(space.size, space.size // 8, replace=False))


def table_path(cache: Path, suite: str, maze: Maze | str, which: str) -> Path:
    """Where a maze's ``screen`` or ``full`` table is cached."""
    name = maze if isinstance(maze, str) else maze.name
    return cache / suite / f"{name}.{which}.json.gz"


def build_table(job: tuple[str, Maze, Site, str, str, DesignSpace]) -> str:
    """Compute and cache one table, ``(suite, maze, site, "screen" or "full", cache folder, space)``,
    unless it is cached already; its path (for a process pool)."""
    suite, maze, site, which, cache, space = job
    path = table_path(Path(cache), suite, maze, which)
    if not path.is_file():
        idx = screen_indices(space) if which == "screen" else None
        evaluate_table(site.scenario(maze), space, None if idx is None else idx.tolist()).save(path)
    return str(path)


def difficulty(table: OutcomeTable) -> dict[str, Any]:
    """The table's difficulty figures: share within 1 %, 0.1 % and 0 of its best, distinct outcomes,
    the best's success probability and true cost, the share of failures, and the one-core seconds."""
    outcomes = table.outcomes()
    best = best_outcome(outcomes)
    distinct = {(float(f"{o.success_probability:.6g}"), float(f"{o.expected_true_cost:.6g}")) for o in outcomes}
    return {"points": len(outcomes), **{f"share_{name}": round(sum(within(o, best, e) for o in outcomes)
                                                              / len(outcomes), 5)
                                        for name, e in (("1pct", 0.01), ("0.1pct", 0.001), ("0", 0.0))},
            "distinct": len(distinct), "best_success": round(best.success_probability, 6),
            "best_cost": round(best.expected_true_cost, 4), "failed": round(sum(o.failed for o in outcomes)
                                                                             / len(outcomes), 4),
            "one_core_seconds": round(table.seconds, 1)}


def training_maze(maze: Maze, site: Site, table: OutcomeTable, space: DesignSpace) -> TrainingMaze:
    """``table`` (of ``maze`` in ``site``, points of ``space``) as the ranking model's training data."""
    return TrainingMaze(maze, [space.point_at(int(i)) for i in table.indices], table.outcomes(), site.scenario(maze))


@dataclass(frozen=True, eq=False)
class LookupEvaluator:
    """Answers points from a table instead of planning (the benchmark's evaluator)."""

    table: OutcomeTable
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
