"""What tuning amounts to, as frozen objects with a plain (JSON) form, ``to_dict``, and the same for people,
``lines``: :class:`StudySummary`, one run (how it ran, the evaluations and cache hits, the time, the best of the
study's trials: what ``mazeplan tune`` prints per maze), and :class:`StoredStudy`, a study a storage holds (its
maze, scenario, strategy and options, its trials, the best of them: what ``mazeplan study show`` prints)."""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any

from mazeplan.errors import MazeplanError
from mazeplan.tune.outcome import Outcome
from mazeplan.tune.space import Point
from mazeplan.tune.store import StudyInfo, StudyStorage, describe_scenario
from mazeplan.tune.study import FrozenTrial, Study, StudyResult, frozen_trials, top_trials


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


@dataclass(frozen=True)
class StoredStudy:
    """A study a storage holds, with its best distinct design points (``top``, best first).

    Attributes:
        info: What the storage records of the study (maze, scenario, strategy, seed, batch, planner, model).
        trials: Every trial of the study.
        top: The best distinct design points among them, best first.
    """

    info: StudyInfo
    trials: list[FrozenTrial]
    top: list[FrozenTrial]

    def to_dict(self) -> dict[str, Any]:
        """The plain form (an item of ``mazeplan study show --json``'s list)."""
        i = self.info
        return {"study": i.name, "maze": i.maze, "maze_hash": i.maze_hash, "scenario": i.scenario,
                "strategy": i.strategy, "seed": i.seed, "batch": i.batch, "planner": i.planner or None,
                "model": i.model or None, "trials": len(self.trials),
                "top": [{"rank": f"R{k}", "design": t.point, "outcome": t.outcome.to_dict()}
                        for k, t in enumerate(self.top)]}

    def lines(self) -> list[str]:
        """The study for people: its header, its scenario, and a table of its top design points."""
        i, trials = self.info, self.trials
        real = sum(not t.cache_hit for t in trials)
        batch = "not known" if i.batch is None else str(i.batch)
        model = f", model {i.model[:12]}" if i.model else ""
        out = [f"{i.maze} (maze {i.maze_hash or 'hash not stored'})  strategy {i.strategy}, seed {i.seed}, "
               f"batch {batch}, planner {i.planner or 'not known'}{model}: {len(trials)} trials ({real} evaluations, "
               f"{len(trials) - real} cache hits)", f"  scenario: {describe_scenario(i.scenario)}"]
        if not self.top:
            return out
        knobs = list(self.top[0].point)
        header = ["rank", *(k.replace("penalty.", "pen.") for k in knobs), "success", "true cost", "sweeps"]
        rows = [[f"R{k}", *(f"{t.point[n]:g}" for n in knobs), f"{t.outcome.success_probability:.4f}",
                 f"{t.outcome.expected_true_cost:.4g}", str(t.outcome.sweeps)] for k, t in enumerate(self.top)]
        widths = [max(len(r[c]) for r in [header, *rows]) for c in range(len(header))]
        return out + ["  " + "  ".join(x.rjust(w) for x, w in zip(r, widths)) for r in [header, *rows]]


def stored_studies(store: str, top: int = 12) -> list[StoredStudy]:
    """Every study of the storage ``store`` (a path or ``sqlite:///`` URL, opened read-only) with its ``top`` best
    distinct design points; a clear error if it holds none.

    Example:
        >>> import tempfile, pathlib
        >>> from mazeplan import parse_text
        >>> from mazeplan.tune import Scenario, create_study, default_space, make_strategy
        >>> path = str(pathlib.Path(tempfile.mkdtemp()) / "s.db")
        >>> study = create_study(Scenario.default(parse_text("S..\\n..G")), default_space(), make_strategy("random"),
        ...                      seed=0, store=path)
        >>> _ = study.run(3, progress=False); study.close()
        >>> [(len(s.trials), len(s.top)) for s in stored_studies(path, top=2)]
        [(3, 2)]
    """
    with StudyStorage(store, read_only=True) as storage:
        studies = storage.studies()
        if not studies:
            raise MazeplanError(f"{store}: the storage holds no studies")
        found = [(info, frozen_trials(storage, sid)) for sid, info in studies]
    return [StoredStudy(info, trials, top_trials(trials, top)) for info, trials in found]
