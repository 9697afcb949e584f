"""Study: ask/tell search of a design space on one scenario, stored and resumable.

The loop: ask the strategy for a batch of ``batch`` points; serve points already evaluated
from the cache (``cache_hits``, no solve); evaluate the rest on the engine (``evaluations``,
real planner solves), results in proposal order; tell the strategy every result in order and
store each trial in its own transaction. Proposals therefore depend only on the seed and the
results, never on the engine or the number of workers.

Resuming: a study is identified by (maze, scenario, space, strategy, seed, strategy options);
opening it again replays the stored trials (the strategy re-proposes them, the store answers)
and goes on where the run stopped. A ``kill -9`` loses at most the batch in flight.
"""

from __future__ import annotations

import hashlib
import json
import time
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mazeplan.errors import MazeplanError
from mazeplan.scenario import Outcome, Scenario, best_outcome, sort_key
from mazeplan.tune.engines import InlineEngine
from mazeplan.tune.space import DesignSpace, Point
from mazeplan.tune.store import Store
from mazeplan.tune.store_file import maze_digest
from mazeplan.tune.strategies.base import Strategy

_POLICY_CACHE: OrderedDict[tuple[str, bytes], tuple[float, float, float, dict[str, float]]] = OrderedDict()
_POLICY_CACHE_SIZE = 4096


@dataclass(frozen=True, eq=False)
class PointEvaluator:
    """Plans with a design point and judges it in the scenario's true world (picklable, for workers).

    A policy equal to one this process already judged reuses that judgement (the plan itself is
    always solved, so planning cost is the point's own); the outcome is the same either way.
    """

    scenario: Scenario
    space: DesignSpace
    cache_policies: bool = True

    def __call__(self, point: Point) -> Outcome:
        design = self.space.to_design(point)
        t0 = time.perf_counter()
        policy, solution, mdp = self.scenario.plan_policy(design)
        seconds = time.perf_counter() - t0
        from mazeplan.rollout import greedy_path

        path = greedy_path(mdp, policy)
        key = (self._world_key(), hashlib.sha1(np.ascontiguousarray(policy).tobytes()).digest())
        judged = _POLICY_CACHE.get(key) if self.cache_policies else None
        if judged is None:
            judged = self.scenario.judge(policy)
            if self.cache_policies:
                _POLICY_CACHE[key] = judged
                if len(_POLICY_CACHE) > _POLICY_CACHE_SIZE:
                    _POLICY_CACHE.popitem(last=False)
        sp, ret, steps, hits = judged
        return Outcome(sp, ret, steps, dict(hits), path.steps, path.reached, int(solution.iterations),
                       int(solution.sweeps), seconds, bool(solution.converged))

    def _world_key(self) -> str:
        return scenario_key(self.scenario)


def scenario_key(scenario: Scenario) -> str:
    """A digest of the maze and the true world."""
    h = hashlib.sha1()
    m = scenario.maze
    h.update(m.terrain.tobytes())
    h.update(json.dumps([m.terrain.shape, m.start, m.goal, m.legend.names, scenario.to_dict()],
                        sort_keys=True, default=str).encode())
    return h.hexdigest()


def _call(job: tuple[Callable[[Point], Outcome], Point]) -> tuple[Outcome, float]:
    fn, point = job
    t0 = time.perf_counter()
    out = fn(point)
    return out, time.perf_counter() - t0


@dataclass(frozen=True)
class Trial:
    """One told trial: its number, point, outcome, whether the cache answered, and its wall time."""

    number: int
    point: Point
    outcome: Outcome
    cache_hit: bool
    seconds: float


@dataclass
class StudyResult:
    """What a run produced."""

    trials: list[Trial] = field(default_factory=list)
    evaluations: int = 0
    cache_hits: int = 0
    seconds: float = 0.0
    resumed: int = 0

    def best(self) -> Trial:
        """The best trial (see :func:`mazeplan.scenario.best_outcome`; fewer sweeps breaks ties)."""
        if not self.trials:
            raise MazeplanError("the study has no trials")
        top = best_outcome([t.outcome for t in self.trials])
        return next(t for t in self.trials if t.outcome is top)

    def top(self, n: int = 12) -> list[Trial]:
        """The ``n`` best distinct points, best first."""
        return top_trials(self.trials, n)

    def _repr_html_(self) -> str:
        """The top design points as a table in Jupyter (:func:`mazeplan.plot.notebook.study_html`)."""
        from mazeplan.plot.notebook import study_html

        return study_html(self)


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
        >>> result = Study(Scenario.default(parse_text("S.b.\\n....\\n...G")), space, GridSearch()).run()
        >>> result.evaluations, result.best().outcome.expected_true_cost
        (4, 5.0)
    """

    def __init__(self, scenario: Scenario, space: DesignSpace, strategy: Strategy, seed: int = 0,
                 store: str | None = None, engine: Any = None, batch: int = 4,
                 evaluator: Callable[[Point], Outcome] | None = None, strategy_id: str = ""):
        space.check_legend(scenario.maze.legend)
        if not (isinstance(batch, int) and batch >= 1):
            raise MazeplanError(f"batch must be a positive number of points, got {batch!r}")
        self.scenario, self.space, self.strategy, self.seed = scenario, space, strategy, int(seed)
        self.engine = engine or InlineEngine()
        self.batch = batch
        self.evaluator = evaluator or PointEvaluator(scenario, space)
        self.store = Store(store) if store else None
        self.key = hashlib.sha1(json.dumps([scenario_key(scenario), space.to_dict(), strategy.name, self.seed,
                                            strategy_id, batch]).encode()).hexdigest()
        self.study_id = (self.store.study_id(self.key, scenario.maze.name, strategy.name, self.seed,
                                             space.to_dict(), scenario.to_dict(), maze_digest(scenario.maze))
                         if self.store else 0)

    def close(self) -> None:
        """Close the store."""
        if self.store:
            self.store.close()

    def run(self, budget: int | None = None, progress: bool = False,
            on_trial: Callable[[Trial], None] | None = None) -> StudyResult:
        """Run until ``budget`` real evaluations (None: until the strategy has nothing left)."""
        if budget is not None and not (isinstance(budget, int) and budget >= 1):
            raise MazeplanError(f"budget must be a positive number of evaluations, got {budget!r}")
        if budget is None and not self.space.discrete:
            raise MazeplanError("a space with continuous knobs needs a --budget")
        limit = budget if budget is not None else self.space.size
        stored = {t.number: t for t in self.store.trials(self.study_id)} if self.store else {}
        t_start = time.perf_counter()
        self.strategy.start(self.space, self.scenario.maze, self.seed, self.scenario)
        result = StudyResult(resumed=len(stored))
        cache: dict[str, Outcome] = {}
        from tqdm import tqdm

        bar = tqdm(total=limit, disable=not progress, unit="eval", desc=self.scenario.maze.name, leave=False)
        asks, max_asks = 0, 50 * limit + 1000
        try:
            while result.evaluations < limit and asks < max_asks:
                proposals: list[Point] = []
                while len(proposals) < self.batch and asks < max_asks:
                    p = self.strategy.ask()
                    asks += 1
                    if p is None:
                        break
                    proposals.append(self.space.check_point(p))
                if not proposals:
                    break
                number0 = len(result.trials)
                todo: dict[str, int] = {}
                for i, p in enumerate(proposals):
                    k = self.space.key(p)
                    if k not in cache and k not in todo and number0 + i not in stored:
                        todo[k] = i
                room = limit - result.evaluations - sum(1 for i in range(len(proposals))
                                                       if number0 + i in stored and not stored[number0 + i].cache_hit)
                jobs = list(todo.items())[:max(room, 0)]
                outs = self.engine.map(_call, [(self.evaluator, proposals[i]) for _, i in jobs]) if jobs else []
                fresh = {k: o for (k, _), o in zip(jobs, outs)}
                for i, p in enumerate(proposals):
                    if result.evaluations >= limit:
                        break
                    number, k = number0 + i, self.space.key(p)
                    if number in stored:
                        st = stored[number]
                        if self.space.key(self.space.check_point(st.design)) != k:
                            raise MazeplanError(f"the store's trial {number} is not what this strategy proposes; "
                                                "the store belongs to another run")
                        trial = Trial(number, p, st.outcome, st.cache_hit, st.seconds)
                    elif k in cache:
                        trial = Trial(number, p, cache[k], True, 0.0)
                    elif k in fresh:
                        outcome, secs = fresh.pop(k)
                        trial = Trial(number, p, outcome, False, secs)
                    else:
                        break  # beyond the budget: not evaluated, not told
                    cache.setdefault(k, trial.outcome)
                    if self.store and number not in stored:
                        self.store.add_trial(self.study_id, number, p, trial.outcome, trial.cache_hit,
                                             self.strategy.name, self.seed, trial.seconds)
                    self.strategy.tell(p, trial.outcome)
                    result.trials.append(trial)
                    if trial.cache_hit:
                        result.cache_hits += 1
                    else:
                        result.evaluations += 1
                        bar.update(1)
                    if on_trial:
                        on_trial(trial)
        finally:
            bar.close()
        result.seconds = time.perf_counter() - t_start
        return result
