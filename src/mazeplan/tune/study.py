"""Study: ask/tell search of a design space on one scenario, stored and resumable.

:meth:`Study.ask` returns the strategy's next ``batch`` proposals (q points at once, default 8);
:meth:`Study.tell` records one evaluated point (in the store, in its own transaction, and to the
strategy). :meth:`Study.run` is built on them: ask a batch; serve points already evaluated from
the cache (``cache_hits``, no solve); evaluate the rest on the engine in one batched solve per
worker (``evaluations``, real planner solves); tell every result in proposal order. Proposals
therefore depend only on the seed, the batch size and the results, never on the engine or the
number of workers.

Resuming: a study is identified by (maze, scenario, space, strategy, seed, strategy options,
batch); opening it again replays the stored trials (the strategy re-proposes them, the store
answers) and goes on where the run stopped. A ``kill -9`` loses at most the batch in flight.
"""

from __future__ import annotations

import hashlib
import json
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mazeplan.errors import MazeplanError
from mazeplan.jupyter import NotebookHTML
from mazeplan.tune.engines import InlineEngine
from mazeplan.tune.outcome import Outcome, best_outcome, sort_key
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import DesignSpace, Point
from mazeplan.tune.store import Store
from mazeplan.tune.store_file import maze_digest
from mazeplan.tune.strategies.base import Strategy

#: The default number of points proposed and evaluated together.
DEFAULT_BATCH = 8


@dataclass(frozen=True, eq=False)
class PointEvaluator:
    """Plans with design points and judges them in the scenario's true world (picklable, for workers).

    ``evaluate_many`` plans a list of points with one batched solve
    (:meth:`~mazeplan.tune.scenario.Scenario.evaluate_many`); calling it evaluates one point.
    """

    scenario: Scenario
    space: DesignSpace

    def __call__(self, point: Point) -> Outcome:
        return self.evaluate_many([point])[0]

    def evaluate_many(self, points: Sequence[Point]) -> list[Outcome]:
        """The outcomes of ``points``, in order."""
        return self.scenario.evaluate_many([self.space.to_design(p) for p in points])


def _call(job: tuple[Callable[[Point], Outcome], Sequence[Point]]) -> list[tuple[Outcome, float]]:
    """Evaluate a chunk of points (batched when the evaluator can): (outcome, its share of the wall time)."""
    fn, points = job
    t0 = time.perf_counter()
    many = getattr(fn, "evaluate_many", None)
    outs = list(many(points)) if many is not None else [fn(p) for p in points]
    share = (time.perf_counter() - t0) / max(1, len(points))
    return [(o, share) for o in outs]


def evaluate_points(evaluator: Callable[[Point], Outcome], points: Sequence[Point],
                    engine: Any = None) -> list[tuple[Outcome, float]]:
    """(outcome, seconds) of each point, in order: the points split into one chunk per worker of
    ``engine`` (default inline), each chunk one batched solve when the evaluator has ``evaluate_many``."""
    if not points:
        return []
    engine = engine or InlineEngine()
    parts = np.array_split(np.arange(len(points)), min(len(points), engine.workers))
    chunks = engine.map(_call, [(evaluator, [points[int(i)] for i in part]) for part in parts])
    return [pair for chunk in chunks for pair in chunk]


@dataclass(frozen=True)
class Trial:
    """One told trial: its number, point, outcome, whether the cache answered, and its wall time."""

    number: int
    point: Point
    outcome: Outcome
    cache_hit: bool
    seconds: float


@dataclass
class StudyResult(NotebookHTML):
    """What a run produced."""

    trials: list[Trial] = field(default_factory=list)
    evaluations: int = 0
    cache_hits: int = 0
    seconds: float = 0.0
    resumed: int = 0

    def best(self) -> Trial:
        """The best trial (see :func:`mazeplan.tune.outcome.best_outcome`; fewer sweeps breaks ties)."""
        if not self.trials:
            raise MazeplanError("the study has no trials")
        top = best_outcome([t.outcome for t in self.trials])
        return next(t for t in self.trials if t.outcome is top)

    def top(self, n: int = 12) -> list[Trial]:
        """The ``n`` best distinct points, best first."""
        return top_trials(self.trials, n)



def top_trials(trials: list[Trial], n: int = 12) -> list[Trial]:
    """The ``n`` best distinct design points among ``trials``, best first."""
    seen: dict[str, Trial] = {}
    for t in trials:
        seen.setdefault(json.dumps(t.point, sort_keys=True), t)
    return sorted(seen.values(), key=lambda t: sort_key(t.outcome))[:n]


class Study:
    """Search ``space`` on ``scenario`` with ``strategy``.

    Example:
        >>> from mazeplan import parse_text
        >>> from mazeplan.tune.space import DesignSpace, Knob
        >>> from mazeplan.tune.strategies import GridSearch
        >>> space = DesignSpace([Knob("penalty.speed_bump", (0.0, -10.0)), Knob("gamma", (0.9, 0.99))])
        >>> study = Study(Scenario.default(parse_text("S.b.\\n....\\n...G")), space, GridSearch())
        >>> points = study.ask()
        >>> trials = [study.tell(p, o) for p, o in zip(points, study.evaluate(points))]
        >>> len(trials), study.result.best().outcome.expected_true_cost
        (4, 5.0)
    """

    def __init__(self, scenario: Scenario, space: DesignSpace, strategy: Strategy, seed: int = 0,
                 store: str | None = None, engine: Any = None, batch: int = DEFAULT_BATCH,
                 evaluator: Callable[[Point], Outcome] | None = None, strategy_id: str = ""):
        space.check_legend(scenario.maze.legend)
        if not (isinstance(batch, int) and batch >= 1):
            raise MazeplanError(f"batch must be a positive number of points, got {batch!r}")
        self.scenario, self.space, self.strategy, self.seed = scenario, space, strategy, int(seed)
        self.engine = engine or InlineEngine()
        self.batch = batch
        self.evaluator = evaluator or PointEvaluator(scenario, space)
        self.store = Store(store) if store else None
        self.key = hashlib.sha1(json.dumps([scenario.key, scenario.planner, space.to_dict(), strategy.name,
                                            self.seed, strategy_id, batch]).encode()).hexdigest()
        self.study_id = (self.store.study_id(self.key, scenario.maze.name, strategy.name, self.seed,
                                             space.to_dict(), scenario.to_dict(), maze_digest(scenario.maze))
                         if self.store else 0)
        self._stored = {t.number: t for t in self.store.trials(self.study_id)} if self.store else {}
        self.result = StudyResult(resumed=len(self._stored))
        self._cache: dict[str, Outcome] = {}
        self.strategy.start(space, scenario.maze, self.seed, scenario)

    def close(self) -> None:
        """Close the store."""
        if self.store:
            self.store.close()

    def ask(self, n: int | None = None) -> list[Point]:
        """The strategy's next ``n`` (default ``batch``) proposals, checked; fewer when it runs out."""
        return [self.space.check_point(p) for p in self.strategy.ask_batch(self.batch if n is None else n)]

    def evaluate(self, points: Sequence[Point]) -> list[Outcome]:
        """Plan and judge ``points`` on the engine (one batched solve per worker); outcomes in order."""
        return [o for o, _ in evaluate_points(self.evaluator, points, self.engine)]

    def tell(self, point: Point, outcome: Outcome, seconds: float = 0.0, cache_hit: bool = False) -> Trial:
        """Record the outcome of the next proposed point: the store (unless it holds that trial
        already, from the run being resumed), the strategy and :attr:`result`."""
        number = len(self.result.trials)
        p = self.space.check_point(point)
        k = self.space.key(p)
        stored = self._stored.get(number)
        if stored is not None and self.space.key(self.space.check_point(stored.design)) != k:
            raise MazeplanError(f"the store's trial {number} is not what this strategy proposes; "
                                "the store belongs to another run")
        trial = Trial(number, p, outcome, cache_hit, seconds)
        self._cache.setdefault(k, outcome)
        if self.store and stored is None:
            self.store.add_trial(self.study_id, number, p, outcome, cache_hit, self.strategy.name, self.seed, seconds)
        self.strategy.tell(p, outcome)
        self.result.trials.append(trial)
        if cache_hit:
            self.result.cache_hits += 1
        else:
            self.result.evaluations += 1
        return trial

    def run(self, budget: int | None = None, progress: bool = False,
            on_trial: Callable[[Trial], None] | None = None) -> StudyResult:
        """Run until ``budget`` real evaluations in all (None: until the strategy has nothing left)."""
        if budget is not None and not (isinstance(budget, int) and budget >= 1):
            raise MazeplanError(f"budget must be a positive number of evaluations, got {budget!r}")
        if budget is None and not self.space.discrete:
            raise MazeplanError("a space with continuous knobs needs a --budget")
        limit = budget if budget is not None else self.space.size
        result = self.result
        t_start = time.perf_counter()
        from tqdm import tqdm

        bar = tqdm(total=limit, initial=result.evaluations, disable=not progress, unit="eval",
                   desc=self.scenario.maze.name, leave=False)
        asked, max_asked = 0, 50 * limit + 1000
        try:
            while result.evaluations < limit and asked < max_asked:
                proposals = self.ask()
                asked += max(1, len(proposals))
                if not proposals:
                    break
                fresh = self._evaluate_new(proposals, limit - result.evaluations)
                for p in proposals:
                    if result.evaluations >= limit:
                        break
                    number, k = len(result.trials), self.space.key(p)
                    stored = self._stored.get(number)
                    if stored is not None:
                        args = (stored.outcome, stored.seconds, stored.cache_hit)
                    elif k in self._cache:
                        args = (self._cache[k], 0.0, True)
                    elif k in fresh:
                        args = (*fresh.pop(k), False)
                    else:
                        break  # beyond the budget: not evaluated, not told
                    trial = self.tell(p, *args)
                    if not trial.cache_hit:
                        bar.update(1)
                    if on_trial:
                        on_trial(trial)
        finally:
            bar.close()
        result.seconds += time.perf_counter() - t_start
        return result

    def _evaluate_new(self, proposals: list[Point], room: int) -> dict[str, tuple[Outcome, float]]:
        """Evaluate, in one batch, the proposals neither stored nor cached (at most ``room`` real evaluations
        counting the stored ones met on the way): point key -> (outcome, seconds)."""
        number0 = len(self.result.trials)
        todo: dict[str, int] = {}
        for i, p in enumerate(proposals):
            k = self.space.key(p)
            stored = self._stored.get(number0 + i)
            if stored is not None:
                room -= 0 if stored.cache_hit else 1
            elif k not in self._cache and k not in todo:
                todo[k] = i
        jobs = list(todo.items())[:max(room, 0)]
        outs = evaluate_points(self.evaluator, [proposals[i] for _, i in jobs], self.engine)
        return {k: o for (k, _), o in zip(jobs, outs)}
