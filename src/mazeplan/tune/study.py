"""Study: ask/tell search of a design space on one scenario, stored and resumable.

:func:`create_study` opens the store and starts the strategy (the heavy work);
:meth:`Study.ask` returns the strategy's next ``batch`` proposals (q points at once, default 8) as
:class:`Trial` handles, each numbered when asked; :meth:`Study.tell` records a trial's outcome (in
the store, in its own transaction, and to the strategy) and returns its :class:`FrozenTrial`, in
whatever order trials are told. :meth:`Study.run` is built on them: ask a batch; serve points already evaluated from
the cache (``cache_hits``, no solve); evaluate the rest on the engine in one batched solve per
worker (``evaluations``, real planner solves, by the evaluators of :mod:`mazeplan.tune.evaluators`);
tell every result in proposal order. Proposals therefore depend only on the seed, the batch size and
the results, never on the engine or the number of workers.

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

from mazeplan.errors import MazeplanError
from mazeplan.jupyter import NotebookHTML
from mazeplan.limits import check_count
from mazeplan.tune.engines import Engine, InlineEngine
from mazeplan.tune.evaluators import Evaluator, PointEvaluator, as_evaluator, evaluate_points
from mazeplan.tune.outcome import Outcome, best_outcome, sort_key
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import DesignSpace, Point
from mazeplan.tune.store import StoredTrial, StudyInfo, StudyStorage, maze_digest
from mazeplan.tune.strategies.base import Strategy

#: The default number of points proposed and evaluated together.
DEFAULT_BATCH = 8


@dataclass(frozen=True)
class Trial:
    """A proposed point waiting for its outcome: what :meth:`Study.ask` returns and :meth:`Study.tell` takes."""

    number: int
    point: Point


@dataclass(frozen=True)
class FrozenTrial:
    """A told trial: its number, point, outcome, whether the cache answered, and its wall time."""

    number: int
    point: Point
    outcome: Outcome
    cache_hit: bool
    seconds: float


@dataclass
class StudyResult(NotebookHTML):
    """What a run produced."""

    trials: list[FrozenTrial] = field(default_factory=list)
    evaluations: int = 0
    cache_hits: int = 0
    seconds: float = 0.0
    resumed: int = 0

    def best(self) -> FrozenTrial:
        """The best trial (see :func:`mazeplan.tune.outcome.best_outcome`; fewer sweeps breaks ties)."""
        if not self.trials:
            raise MazeplanError("the study has no trials")
        top = best_outcome([t.outcome for t in self.trials])
        return next(t for t in self.trials if t.outcome is top)

    def top(self, n: int = 12) -> list[FrozenTrial]:
        """The ``n`` best distinct points, best first."""
        return top_trials(self.trials, n)


def top_trials(trials: list[FrozenTrial], n: int = 12) -> list[FrozenTrial]:
    """The ``n`` best distinct design points among ``trials``, best first."""
    seen: dict[str, FrozenTrial] = {}
    for t in trials:
        seen.setdefault(json.dumps(t.point, sort_keys=True), t)
    return sorted(seen.values(), key=lambda t: sort_key(t.outcome))[:n]


def frozen_trials(storage: StudyStorage, study_id: int) -> list[FrozenTrial]:
    """The trials ``storage`` holds of the study ``study_id`` (:meth:`~mazeplan.tune.store.storage.StudyStorage.trials`)
    as :class:`FrozenTrial`, in number order."""
    return [FrozenTrial(t.number, t.design, t.outcome, t.cache_hit, t.seconds) for t in storage.trials(study_id)]


def create_study(scenario: Scenario, space: DesignSpace, strategy: Strategy, seed: int = 0,
                 store: str | None = None, engine: Engine | None = None, batch: int = DEFAULT_BATCH,
                 evaluator: Evaluator | Callable[[Point], Outcome] | None = None, strategy_id: str = "") -> Study:
    """A study of ``space`` on ``scenario`` with ``strategy``: checked, its store opened (the trials of
    a run being resumed read back) and the strategy started.

    Example:
        >>> from mazeplan import parse_text
        >>> from mazeplan.tune.space import DesignSpace, Knob
        >>> from mazeplan.tune.strategies import GridSearch
        >>> space = DesignSpace([Knob("penalty.speed_bump", (0.0, -10.0)), Knob("gamma", (0.9, 0.99))])
        >>> study = create_study(Scenario.default(parse_text("S.b.\\n....\\n...G")), space, GridSearch())
        >>> trials = study.ask()
        >>> done = [study.tell(t, o) for t, o in zip(trials, study.evaluate([t.point for t in trials]))]
        >>> len(done), study.result.best().outcome.expected_true_cost
        (4, 5.0)
    """
    space.check_legend(scenario.maze.legend)
    check_count("batch", batch)
    seed = int(seed)
    key = hashlib.sha1(json.dumps([scenario.key, scenario.planner_name, space.to_dict(), strategy.name,
                                   seed, strategy_id, batch]).encode()).hexdigest()
    opened = StudyStorage(store, hint="give another --store") if store else None
    study_id, stored = 0, {}
    if opened:
        try:
            study_id = opened.open_study(StudyInfo(key, scenario.maze.name, maze_digest(scenario.maze), strategy.name,
                                                   seed, space.to_dict(), scenario.to_dict(), batch,
                                                   scenario.planner_name, strategy_id), space)
            stored = {t.number: t for t in opened.trials(study_id)}
        except BaseException:
            opened.close()
            raise
    strategy.start(space, scenario, seed)
    return Study(scenario, space, strategy, seed, engine or InlineEngine(), batch,
                 as_evaluator(evaluator or PointEvaluator(scenario, space)), opened, study_id, stored)


class Study:
    """A search of ``space`` on ``scenario`` with ``strategy``, made by :func:`create_study`."""

    def __init__(self, scenario: Scenario, space: DesignSpace, strategy: Strategy, seed: int, engine: Engine,
                 batch: int, evaluator: Evaluator, store: StudyStorage | None, study_id: int,
                 stored: dict[int, StoredTrial]):
        self.scenario, self.space, self.strategy, self.seed = scenario, space, strategy, seed
        self.engine, self.batch, self.evaluator = engine, batch, evaluator
        self.store, self.study_id, self._stored = store, study_id, stored
        self.result = StudyResult(resumed=len(stored))
        self._cache: dict[str, Outcome] = {}
        self._asked = 0
        self._planned = batch  # evaluations the current run expects (its budget): picks the kernels

    def __enter__(self) -> Study:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Close the store."""
        if self.store:
            self.store.close()

    def ask(self, n: int | None = None) -> list[Trial]:
        """The strategy's next ``n`` (default ``batch``) proposals, checked and numbered; fewer when it runs out."""
        points = [self.space.check_point(p) for p in self.strategy.ask_batch(self.batch if n is None else n)]
        trials = [Trial(self._asked + i, p) for i, p in enumerate(points)]
        self._asked += len(trials)
        return trials

    def evaluate(self, points: Sequence[Point]) -> list[Outcome]:
        """Plan and judge ``points`` on the engine (one batched solve per worker); outcomes in order."""
        return [o for o, _ in evaluate_points(self.evaluator, points, self.engine)]

    def tell(self, trial: Trial, outcome: Outcome, seconds: float = 0.0, cache_hit: bool = False) -> FrozenTrial:
        """Record the outcome of an asked trial: the store (unless it holds that trial already, from
        the run being resumed), the strategy and :attr:`result`."""
        k = self.space.key(trial.point)
        stored = self._stored.get(trial.number)
        if stored is not None and self.space.key(self.space.check_point(stored.design)) != k:
            raise MazeplanError(f"the store's trial {trial.number} is not what this strategy proposes; "
                                "the store belongs to another run")
        done = FrozenTrial(trial.number, trial.point, outcome, cache_hit, seconds)
        self._cache.setdefault(k, outcome)
        if self.store and stored is None:
            held = self.store.add_trial(self.study_id, trial.number, trial.point, outcome, cache_hit, seconds)
            if held is not None and self.space.key(self.space.check_point(held.design)) != k:
                raise MazeplanError(f"the store's trial {trial.number} is not what this strategy proposes; "
                                    "the store belongs to another run")
        self.strategy.tell(trial.point, outcome)
        self.result.trials.append(done)
        if cache_hit:
            self.result.cache_hits += 1
        else:
            self.result.evaluations += 1
        return done

    def all_trials(self) -> list[FrozenTrial]:
        """Every trial of the study: the stored ones (those of the runs before, and of other processes
        running it meanwhile) and those told; in number order."""
        if not self.store:
            return list(self.result.trials)
        return frozen_trials(self.store, self.study_id)

    def best(self) -> FrozenTrial:
        """The best trial of the whole study (all its trials, not only this run's): the first of
        :func:`top_trials`, as ``mazeplan study show`` ranks them."""
        trials = self.all_trials()
        if not trials:
            raise MazeplanError("the study has no trials")
        return top_trials(trials, 1)[0]

    def known(self, trial: Trial) -> tuple[Outcome, float, bool] | None:
        """(outcome, seconds, cache hit) of ``trial`` without planning: the store's (the run being
        resumed), else the cache's (a point told before); None when it must be evaluated."""
        stored = self._stored.get(trial.number)
        if stored is not None:
            return stored.outcome, stored.seconds, stored.cache_hit
        cached = self._cache.get(self.space.key(trial.point))
        return None if cached is None else (cached, 0.0, True)

    def run(self, budget: int | None = None, progress: bool = False,
            on_trial: Callable[[FrozenTrial], None] | None = None) -> StudyResult:
        """Run until ``budget`` real evaluations in all (None: until the strategy has nothing left)."""
        if budget is not None:
            check_count("budget", budget)
        if budget is None and not self.space.discrete:
            raise MazeplanError("a space with continuous knobs needs a --budget")
        limit = budget if budget is not None else self.space.size
        result = self.result
        self._planned = limit
        t_start = time.perf_counter()
        bar = None
        if progress:  # tqdm only when it shows (its import costs tens of milliseconds)
            from tqdm import tqdm

            bar = tqdm(total=limit, initial=result.evaluations, unit="eval", desc=self.scenario.maze.name, leave=False)
        asked, max_asked = 0, 50 * limit + 1000
        try:
            while result.evaluations < limit and asked < max_asked:
                proposals = self.ask()
                asked += max(1, len(proposals))
                if not proposals:
                    break
                fresh = self._evaluate_new(proposals, limit - result.evaluations)
                for t in proposals:
                    if result.evaluations >= limit:
                        break
                    answer = self.known(t) or fresh.pop(self.space.key(t.point), None)
                    if answer is None:
                        break  # beyond the budget: not evaluated, not told
                    done = self.tell(t, *answer)
                    if bar is not None and not done.cache_hit:
                        bar.update(1)
                    if on_trial:
                        on_trial(done)
        finally:
            if bar is not None:
                bar.close()
        result.seconds += time.perf_counter() - t_start
        return result

    def _evaluate_new(self, proposals: list[Trial], room: int) -> dict[str, tuple[Outcome, float, bool]]:
        """Evaluate, in one batch, the proposals :meth:`known` cannot answer (at most ``room`` real
        evaluations, counting the stored ones met on the way): point key -> (outcome, seconds, False)."""
        todo: dict[str, Point] = {}
        for t in proposals:
            answer = self.known(t)
            if answer is None:
                todo.setdefault(self.space.key(t.point), t.point)
            elif t.number in self._stored and not answer[2]:
                room -= 1
        jobs = list(todo.items())[:max(room, 0)]
        outs = evaluate_points(self.evaluator, [p for _, p in jobs], self.engine, self._planned)
        return {k: (o, sec, False) for (k, _), (o, sec) in zip(jobs, outs)}
