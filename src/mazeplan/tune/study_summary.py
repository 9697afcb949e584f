"""What one tuning run amounts to, as one frozen object: how it ran (strategy, seed, engine, the evaluations and
cache hits, the time) and the best of the study's trials; :meth:`StudySummary.to_dict` is its plain (JSON) form and
:meth:`StudySummary.lines` the same for people (what ``mazeplan tune`` prints per maze, with ``--json`` or without)."""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any

from mazeplan.tune.outcome import Outcome
from mazeplan.tune.space import Point
from mazeplan.tune.study import Study, StudyResult


@dataclass(frozen=True)
class StudySummary:
    """One maze's tuning run.

    Attributes:
        maze: The maze as the user named it (a path).
        strategy, seed, batch, planner, engine: How the study ran.
        evaluations, cache_hits, resumed_trials: This run's new evaluations, its points found in the cache, and
            the trials a stored study already held.
        seconds: Wall time of the run.
        store: The study's store (None: kept in memory).
        study_trials: Every trial of the study, this run's and the runs' before.
        best_design, best_outcome: The best of those trials.
    """

    maze: str
    strategy: str
    seed: int
    batch: int
    planner: str
    engine: str
    evaluations: int
    cache_hits: int
    resumed_trials: int
    seconds: float
    store: str | None
    study_trials: int
    best_design: Point
    best_outcome: Outcome

    @classmethod
    def of(cls, study: Study, result: StudyResult, seconds: float, **how: Any) -> StudySummary:
        """The summary of ``result``, a run of ``study`` that took ``seconds``; ``how``: the fields that say how it
        ran (``maze``, ``strategy``, ``seed``, ``batch``, ``planner``, ``engine``, ``store``).

        Example:
            >>> from mazeplan import parse_text
            >>> from mazeplan.tune import Scenario, create_study, default_space, make_strategy
            >>> study = create_study(Scenario.default(parse_text("S..\\n...\\n..G")), default_space(),
            ...                      make_strategy("random"), seed=0)
            >>> s = StudySummary.of(study, study.run(4, progress=False), 0.5, maze="m.txt", strategy="random",
            ...                     seed=0, batch=8, planner="fast", engine="local", store=None)
            >>> s.evaluations, s.study_trials, s.lines()[0]
            (4, 4, 'm.txt: 4 evaluations, 0 cache hits, 0.50 s')
        """
        best = study.best()  # of all the study's trials, also those of the runs before
        return cls(evaluations=result.evaluations, cache_hits=result.cache_hits, resumed_trials=result.resumed,
                   seconds=seconds, study_trials=len(study.all_trials()), best_design=best.point,
                   best_outcome=best.outcome, **how)

    def to_dict(self) -> dict[str, Any]:
        """The plain form (``mazeplan tune --json``'s line; seconds to 4 decimals)."""
        return {"maze": self.maze, "strategy": self.strategy, "seed": self.seed, "batch": self.batch,
                "planner": self.planner, "engine": self.engine, "evaluations": self.evaluations,
                "cache_hits": self.cache_hits, "resumed_trials": self.resumed_trials,
                "seconds": round(self.seconds, 4), "store": self.store, "study_trials": self.study_trials,
                "best": {"design": self.best_design, "outcome": self.best_outcome.to_dict()}}

    def to_json(self) -> str:
        """:meth:`to_dict` as one JSON line."""
        return json.dumps(self.to_dict())

    def lines(self) -> list[str]:
        """The summary for people: the run, the best design, its outcome."""
        o = self.best_outcome
        resumed = f" (resumed {self.resumed_trials} stored trials)" if self.resumed_trials else ""
        return [f"{self.maze}: {self.evaluations} evaluations, {self.cache_hits} cache hits, {self.seconds:.2f} s"
                + resumed,
                f"  best of the study's {self.study_trials} trials: "
                + ", ".join(f"{k}={v:g}" for k, v in self.best_design.items()),
                f"  success {o.success_probability:.4f}, expected true cost {o.expected_true_cost:.4g}, "
                f"path {o.path_steps} steps, planning {o.iterations} iterations / {o.sweeps} sweeps"]
