"""The strategy interface."""

from __future__ import annotations

from abc import ABC, abstractmethod

from mazeplan.tune.outcome import Outcome
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import DesignSpace, Point


class Strategy(ABC):
    """Proposes design points (``ask``, or ``ask_batch`` for q at once) and learns from their outcomes (``tell``).

    ``start`` is called once before the first ``ask``. A strategy may be asked several times
    before it is told (a batch in flight); proposals depend only on the seed and on what it was
    told, in order, so they are the same whatever engine evaluates them.
    """

    name = "strategy"

    def start(self, space: DesignSpace, scenario: Scenario, seed: int) -> None:
        """Prepare for a search of ``space`` on the scenario's maze, judged in its true world."""
        self.space = space
        self.scenario = scenario
        self.maze = scenario.maze
        self.seed = seed

    @abstractmethod
    def ask(self) -> Point | None:
        """The next design point, or None when the strategy has nothing left to propose."""

    def ask_batch(self, n: int) -> list[Point]:
        """The next ``n`` design points (fewer when the strategy runs out); by default ``ask`` n times."""
        out: list[Point] = []
        while len(out) < n:
            p = self.ask()
            if p is None:
                break
            out.append(p)
        return out

    def tell(self, point: Point, outcome: Outcome) -> None:  # noqa: B027
        """Learn the outcome of a proposed point (default: nothing to learn)."""
