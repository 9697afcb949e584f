"""A study declares its whole budget to the kernel choice, in every worker, so a small maze tuned at a large
budget runs on the compiled kernels and a resumed run or a worker chooses as the first run did."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

from mazeplan._kernels import expected_solves
from mazeplan.tune.engines import LocalEngine
from mazeplan.tune.evaluators import PointEvaluator, evaluate_points
from mazeplan.tune.outcome import Outcome
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import Point
from mazeplan.tune.strategies import make_strategy
from mazeplan.tune.study import create_study


@dataclass(frozen=True)
class Declared:
    """Evaluates as the scenario does and notes the count each call was declared (picklable, for workers)."""

    inner: PointEvaluator

    def evaluate_many(self, points: Sequence[Point]) -> list[Outcome]:
        return [replace(o, sweeps=expected_solves()) for o in self.inner.evaluate_many(points)]


def test_a_study_declares_its_budget_in_every_worker(maze, small_space) -> None:
    ev = Declared(PointEvaluator(Scenario.default(maze), small_space))
    with LocalEngine(workers=2) as engine:
        result = create_study(Scenario.default(maze), small_space, make_strategy("random"), seed=1, engine=engine,
                              evaluator=ev, batch=4).run(budget=12)
    assert {t.outcome.sweeps for t in result.trials if not t.cache_hit} == {12}


def test_evaluate_points_declares_the_run_or_its_own_points(maze, small_space) -> None:
    ev = Declared(PointEvaluator(Scenario.default(maze), small_space))
    points = [small_space.point_at(i) for i in range(3)]
    assert {o.sweeps for o, _ in evaluate_points(ev, points)} == {3}
    assert {o.sweeps for o, _ in evaluate_points(ev, points, solves=500)} == {500}
