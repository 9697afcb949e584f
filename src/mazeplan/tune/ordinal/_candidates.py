"""Candidates: the design points a model-ranked search chooses from, with their features precomputed.

Every candidate's design terms ``D`` (:func:`~mazeplan.tune.ordinal.features.design_terms` of its
encoding and its features relative to the true world) are computed once per study; a linear
score of all candidates is then one matrix-vector product ``D @ v`` (float32), and so is a
standardised blend of several linear scores, because the mean and the standard deviation of
``D @ v`` follow from the column means and the covariance of ``D`` (``mean @ v`` and
``sqrt(v' C v)``) without forming the scores first.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from threadpoolctl import threadpool_limits

from mazeplan.errors import MazeplanError
from mazeplan.tune.ordinal.features import design_terms
from mazeplan.tune.ordinal.model import TunerModel
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import DesignSpace, Point


@dataclass(frozen=True, eq=False)
class Candidates:
    """Design points with their precomputed features.

    Attributes:
        space: The space the points belong to.
        values: Knob values per point, in ``space.names`` order.  # [N, K]
        levels: Codes of the knob values (which knobs two points share).  # [N, K] int16
        terms: Design terms ``D`` of the model's encoding.  # [N, F] float32
        mean: Column means of ``D``.  # [F]
        cov: Covariance of ``D``'s columns.  # [F, F]
    """

    space: DesignSpace
    values: np.ndarray
    levels: np.ndarray
    terms: np.ndarray
    mean: np.ndarray
    cov: np.ndarray

    @property
    def size(self) -> int:
        """Number of candidates."""
        return int(self.values.shape[0])

    def point(self, i: int) -> Point:
        """Candidate ``i`` as a point."""
        return dict(zip(self.space.names, (float(v) for v in self.values[i])))

    def index(self, point: Point) -> int | None:
        """The candidate equal to ``point``, or None (a point of a discrete space is its own index)."""
        if self.space.discrete:
            try:
                return self.space.index_of(point)
            except MazeplanError:
                return None
        hit = np.flatnonzero((self.values == self.space.values([point])).all(axis=1))
        return int(hit[0]) if hit.size else None

    def scores(self, weights: np.ndarray) -> np.ndarray:
        """``D @ weights`` for every candidate.  # [N] float32"""
        return self.terms @ weights.astype(np.float32)

    def spread(self, weights: np.ndarray) -> tuple[float, float]:
        """(mean, standard deviation) over the candidates of ``D @ weights``, without computing it."""
        var = float(weights @ self.cov @ weights)
        return float(self.mean @ weights), math.sqrt(max(var, 0.0))


def build_candidates(space: DesignSpace, model: TunerModel, scenario: Scenario, pool: int = 4096,
                     seed: int = 0) -> Candidates:
    """All points of a discrete ``space`` (else ``pool`` seeded samples) with the model's design terms.

    Example:
        >>> from mazeplan import parse_text
        >>> from mazeplan.tune.ordinal.model import default_model
        >>> from mazeplan.tune.space import default_space
        >>> model = default_model()
        >>> sc = Scenario.default(parse_text("S.b.o\\n.....\\n.o.bG"))
        >>> c = build_candidates(default_space(), model, sc)
        >>> c.size == default_space().size, bool(np.allclose(c.scores(model.design_weights(sc.maze))[:3],
        ...     model.scores(sc.maze, [c.point(i) for i in range(3)], sc), rtol=1e-4, atol=1e-3))
        (True, True)
    """
    if space.discrete:
        values = space.grid_values()
        codes = np.indices(tuple(len(k.levels) for k in space.knobs)).reshape(len(space.knobs), -1).T  # level numbers
    else:
        rng = np.random.default_rng([seed, 7])
        values = space.values([space.sample(rng) for _ in range(pool)])
        codes = np.stack([np.unique(values[:, k], return_inverse=True)[1] for k in range(values.shape[1])], axis=1)
    with threadpool_limits(1):  # one core: on a busy machine threaded BLAS made this 200x slower
        u = model.encode_values(space, values, scenario)
        terms = design_terms(u, model.pairs)
        mean = terms.mean(axis=0)
        centred = terms - mean
        cov = centred.T @ centred / max(1, len(terms))
    return Candidates(space, values, codes.astype(np.int16), np.ascontiguousarray(terms, dtype=np.float32), mean, cov)
