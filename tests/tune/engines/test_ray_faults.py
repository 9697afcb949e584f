"""A Ray worker killed mid-trial: Ray retries the task and the study ends with the results of a run
without the fault."""

from __future__ import annotations

import os
import signal
from dataclasses import dataclass
from pathlib import Path

import pytest

from mazeplan import parse_text
from mazeplan.tune.evaluators import PointEvaluator
from mazeplan.tune.outcome import Outcome
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import DesignSpace, Knob, Point
from mazeplan.tune.strategies import make_strategy
from mazeplan.tune.study import create_study

ray = pytest.importorskip("ray")

MAZE = parse_text("S...#....\n.##.#.b#.\n.o..b..o.\n.#b##.#..\n...o...bG")
SPACE = DesignSpace([Knob("penalty.speed_bump", (0.0, -2.0, -8.0)), Knob("penalty.oil", (0.0, -4.0)),
                     Knob("gamma", (0.5, 0.9, 0.99))])


@dataclass(frozen=True)
class KillingEvaluator:
    """Evaluates like PointEvaluator, but SIGKILLs its own worker process the first time it meets each
    point of ``victims`` (a flag file per point remembers that it already died there)."""

    inner: PointEvaluator
    flags: str
    victims: tuple[int, ...]

    def __call__(self, point: Point) -> Outcome:
        index = SPACE.index_of(point)
        flag = Path(self.flags) / f"died-{index}"
        if index in self.victims and not flag.exists():
            flag.touch()
            os.kill(os.getpid(), signal.SIGKILL)  # the worker dies mid-trial
        return self.inner(point)


def _summary(result):  # type: ignore[no-untyped-def]
    return [(t.number, t.point, t.outcome.expected_true_cost, t.outcome.success_probability, t.outcome.path_steps)
            for t in result.trials]


def test_a_killed_ray_worker_is_retried_and_the_study_matches_a_clean_run(tmp_path: Path) -> None:
    from mazeplan.tune.engines import RayEngine

    scenario = Scenario.default(MAZE)
    clean = create_study(scenario, SPACE, make_strategy("random"), seed=4, batch=3).run(budget=12)
    victims = tuple(SPACE.index_of(t.point) for t in clean.trials[1:12:4])  # three trials, in three batches
    ray.cloudpickle.register_pickle_by_value(__import__(__name__))  # workers need not import the tests
    started = not ray.is_initialized()
    if started:
        ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, configure_logging=False)
    try:
        engine = RayEngine(retries=2)
        evaluator = KillingEvaluator(PointEvaluator(scenario, SPACE), str(tmp_path), victims)
        faulty = create_study(scenario, SPACE, make_strategy("random"), seed=4, batch=3, engine=engine,
                       evaluator=evaluator).run(budget=12)
    finally:
        if started:
            ray.shutdown()
    assert sorted(int(p.name.split("-")[1]) for p in tmp_path.glob("died-*")) == sorted(victims)  # 3 workers died
    assert _summary(faulty) == _summary(clean)
