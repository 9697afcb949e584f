"""The ranking model's training data: a seeded sample of design points on each training maze, evaluated in its
true world (what ``mazeplan tune-train`` fits :func:`~mazeplan.tune.ordinal.model.train_model` to)."""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from mazeplan.tune.engines import Engine
from mazeplan.tune.evaluators import PointEvaluator, evaluate_points
from mazeplan.tune.ordinal.model import TrainingMaze
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import DesignSpace, Point

#: Points evaluated between two calls of the progress callback.
CHUNK = 64


def sample_points(space: DesignSpace, count: int, seed: int, index: int = 0) -> list[Point]:
    """``count`` distinct points of ``space`` (all of them if it has fewer), drawn without replacement by the
    generator seeded with ``[seed, index]`` (``index``: which training maze, so that each draws its own sample).

    Example:
        >>> from mazeplan.tune.space import default_space
        >>> space = default_space()
        >>> len(sample_points(space, 5, seed=0)), sample_points(space, 5, 0) == sample_points(space, 5, 0)
        (5, True)
    """
    rng = np.random.default_rng([seed, index])
    return [space.point_at(int(j)) for j in rng.permutation(space.size)[:min(count, space.size)]]


def training_data(scenarios: Sequence[Scenario], space: DesignSpace, points: int, seed: int, engine: Engine,
                  progress: Callable[[int], object] | None = None) -> list[TrainingMaze]:
    """For each scenario (a training maze in its true world, the ``i``-th), :func:`sample_points` ``(space,
    points, seed, i)`` evaluated on ``engine``; ``progress(n)`` is called after each chunk of ``n`` evaluations.

    Example:
        >>> from mazeplan import parse_text
        >>> from mazeplan.tune.engines import InlineEngine
        >>> from mazeplan.tune.space import default_space
        >>> sc = Scenario.default(parse_text("S..\\n.b.\\n..G"))
        >>> [len(d.outcomes) for d in training_data([sc, sc], default_space(), 3, seed=0, engine=InlineEngine())]
        [3, 3]
    """
    count = min(points, space.size)
    data = []
    for i, sc in enumerate(scenarios):
        drawn = sample_points(space, count, seed, i)
        ev = PointEvaluator(sc, space)
        outcomes = []
        for k in range(0, count, CHUNK):
            outcomes += [o for o, _ in evaluate_points(ev, drawn[k:k + CHUNK], engine, count)]
            if progress is not None:
                progress(len(drawn[k:k + CHUNK]))
        data.append(TrainingMaze(sc.maze, drawn, outcomes, sc))
    return data


__all__ = ["CHUNK", "sample_points", "training_data"]
