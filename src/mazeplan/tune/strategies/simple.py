"""Exhaustive grid search and random search."""

from __future__ import annotations

import numpy as np

from mazeplan.errors import MazeplanError
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import DesignSpace, Point
from mazeplan.tune.strategies.base import Strategy


class GridSearch(Strategy):
    """Every point of a discrete space in :meth:`DesignSpace.point_at` order (the seed is unused)."""

    name = "grid"

    def start(self, space: DesignSpace, scenario: Scenario, seed: int) -> None:
        if not space.discrete:
            raise MazeplanError("grid search needs levels on every knob; the space has continuous knobs")
        super().start(space, scenario, seed)
        self._next = 0

    def ask(self) -> Point | None:
        if self._next >= self.space.size:
            return None
        self._next += 1
        return self.space.point_at(self._next - 1)


class RandomSearch(Strategy):
    """Uniform random points: without replacement in a discrete space, i.i.d. in a continuous one."""

    name = "random"

    def start(self, space: DesignSpace, scenario: Scenario, seed: int) -> None:
        super().start(space, scenario, seed)
        self._rng = np.random.default_rng(seed)
        self._order = self._rng.permutation(space.size) if space.discrete else None
        self._next = 0

    def ask(self) -> Point | None:
        if self._order is None:
            return self.space.sample(self._rng)
        if self._next >= self._order.size:
            return None
        self._next += 1
        return self.space.point_at(int(self._order[self._next - 1]))
