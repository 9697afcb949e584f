"""Evaluators: what plans with design points and judges them, and how a list of points is split over an engine.

An :class:`Evaluator` has ``evaluate_many(points) -> outcomes``; the scenario's own is
:class:`PointEvaluator` (one batched solve for a list of points), and :class:`OneByOne` wraps a
function of one point. :func:`evaluate_points` splits points into one chunk per worker of an
engine, each chunk one call of the evaluator, the kernels chosen for the whole run's expected solves.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from mazeplan._kernels import expecting
from mazeplan.tune.engines import Engine, InlineEngine
from mazeplan.tune.outcome import Outcome
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import DesignSpace, Point


@runtime_checkable
class Evaluator(Protocol):
    """Plans with design points and judges them: what a study evaluates with (picklable, for workers)."""

    def evaluate_many(self, points: Sequence[Point]) -> list[Outcome]:
        """The outcomes of ``points``, in order."""
        ...


@dataclass(frozen=True, eq=False)
class PointEvaluator:
    """The scenario's evaluator: plans a list of points with one batched solve
    (:meth:`~mazeplan.tune.scenario.Scenario.evaluate_many`) and judges them in its true world;
    calling it evaluates one point."""

    scenario: Scenario
    space: DesignSpace

    def __call__(self, point: Point) -> Outcome:
        return self.evaluate_many([point])[0]

    def evaluate_many(self, points: Sequence[Point]) -> list[Outcome]:
        """The outcomes of ``points``, in order."""
        return self.scenario.evaluate_many([self.space.to_design(p) for p in points])


@dataclass(frozen=True)
class OneByOne:
    """An :class:`Evaluator` made of a function that evaluates one point."""

    fn: Callable[[Point], Outcome]

    def evaluate_many(self, points: Sequence[Point]) -> list[Outcome]:
        """``[fn(p) for p in points]``."""
        return [self.fn(p) for p in points]


def as_evaluator(fn: Evaluator | Callable[[Point], Outcome]) -> Evaluator:
    """``fn`` if it is an :class:`Evaluator`, else a one-point function wrapped in :class:`OneByOne`."""
    return fn if isinstance(fn, Evaluator) else OneByOne(fn)


def _call(job: tuple[Evaluator, Sequence[Point], int]) -> list[tuple[Outcome, float]]:
    """Evaluate a chunk of points in one call: (outcome, its share of the wall time); the kernels are
    chosen for the whole run's expected solves (:func:`~mazeplan._kernels.expecting`)."""
    evaluator, points, solves = job
    t0 = time.perf_counter()
    with expecting(solves):
        outs = list(evaluator.evaluate_many(points))
    share = (time.perf_counter() - t0) / max(1, len(points))
    return [(o, share) for o in outs]


def evaluate_points(evaluator: Evaluator | Callable[[Point], Outcome], points: Sequence[Point],
                    engine: Engine | None = None, solves: int | None = None) -> list[tuple[Outcome, float]]:
    """(outcome, seconds) of each point, in order: the points split into one chunk per worker of
    ``engine`` (default inline), each chunk one call of the evaluator; ``solves`` is how many points
    the whole run will evaluate (default: these), which picks the kernels every worker uses.

    Example:
        >>> from mazeplan import parse_text
        >>> from mazeplan.tune.space import Knob
        >>> space = DesignSpace([Knob("penalty.speed_bump", (0.0, -10.0)), Knob("gamma", (0.99,))])
        >>> sc = Scenario.default(parse_text("S.b.\\n....\\n...G"))
        >>> [o.expected_true_cost for o, _ in evaluate_points(PointEvaluator(sc, space), list(space.points()))]
        [10.0, 5.0]
    """
    if not points:
        return []
    engine = engine or InlineEngine()
    ev = as_evaluator(evaluator)
    total = len(points) if solves is None else solves
    parts = np.array_split(np.arange(len(points)), min(len(points), engine.workers))
    chunks = engine.map(_call, [(ev, [points[int(i)] for i in part], total) for part in parts])
    return [pair for chunk in chunks for pair in chunk]
