"""Strategy runs of the tuner benchmark on a maze's ground truth: one run, every strategy and seed
on one maze (:func:`maze_runs`), and the oracle ceiling.

A run is a real :class:`~mazeplan.tune.study.Study` (batches of q points, the study's cache,
the strategy's asks, tells and refits) whose evaluator answers from the ground-truth table
instead of planning. It records, for each target eps, the evaluations until the best-so-far
point is within eps of the best (the number of the first trial that is, counting real
evaluations in the order the study tells them) and the seconds until then: the run's own wall
time (everything the tuner does) plus the recorded one-core cost of every point of every batch
evaluated so far (:mod:`mazeplan.bench.tuner.truth`; a batch is paid in full when it is
evaluated). A run stops at the exact best or at its cap.
"""

from __future__ import annotations

import contextlib
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mazeplan.bench.tuner.suites import Site
from mazeplan.bench.tuner.truth import LookupEvaluator, OutcomeTable
from mazeplan.maze import Maze
from mazeplan.tune.ordinal.model import TunerModel
from mazeplan.tune.outcome import Outcome, best_outcome, within
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import DesignSpace, Point
from mazeplan.tune.strategies import make_strategy
from mazeplan.tune.study import FrozenTrial, create_study

#: Targets: within 1 %, 0.1 % and 0 of the best outcome.
EPSILONS = (0.01, 0.001, 0.0)
#: Caps on real evaluations (RULES.md); the others may search the whole space.
CAPS = {"tpe": 400, "tpe_mv": 400, "smac": 400, "qmc": 2000}
#: Points per ask.
BATCH = 8


class _StopError(Exception):
    pass


@dataclass(eq=False)
class ChargingEvaluator:
    """A :class:`LookupEvaluator` that adds up the recorded cost of every point it is asked for."""

    lookup: LookupEvaluator
    charged: float = 0.0
    batches: list[int] = field(default_factory=list)

    def __call__(self, point: Point) -> Outcome:
        return self.evaluate_many([point])[0]

    def evaluate_many(self, points: Sequence[Point]) -> list[Outcome]:
        """The table's outcomes, charging each point's recorded cost."""
        self.charged += sum(self.lookup.cost(p) for p in points)
        self.batches.append(len(points))
        return [self.lookup(p) for p in points]


def run_one(scenario: Scenario, table: OutcomeTable, space: DesignSpace, strategy: str, seed: int,
            model: TunerModel | None, cap: int, batch: int = 8) -> dict[str, Any]:
    """One run: evaluations and seconds to each target, and the best-so-far regret after each evaluation."""
    best = best_outcome(table.outcomes())
    charger = ChargingEvaluator(LookupEvaluator(table, space))
    hit: dict[float, tuple[int, float]] = {}
    regret: list[float] = []
    times: list[float] = []
    state: dict[str, Any] = {"evals": 0, "best": None}
    t0 = time.perf_counter()

    def on_trial(trial: FrozenTrial) -> None:
        o = trial.outcome
        if state["best"] is None or best_outcome([state["best"], o]) is o:
            state["best"] = o
        b = state["best"]
        now = time.perf_counter() - t0 + charger.charged
        if not trial.cache_hit:
            state["evals"] += 1
            times.append(round(now, 5))
            regret.append(_regret(b, best))
        for eps in EPSILONS:
            if eps not in hit and within(b, best, eps):
                hit[eps] = (int(state["evals"]), now)
        if 0.0 in hit:
            raise _StopError

    options = {"model": model} if strategy == "ordinal" else {}
    study = create_study(scenario, space, make_strategy(strategy, **options), seed=seed, evaluator=charger, batch=batch)
    with contextlib.suppress(_StopError):
        study.run(budget=cap, on_trial=on_trial)
    return {"evals": {str(e): hit[e][0] if e in hit else None for e in EPSILONS},
            "seconds": {str(e): round(hit[e][1], 5) if e in hit else None for e in EPSILONS},
            "regret": [round(r, 5) for r in regret], "times": times,
            "overhead_seconds": round(time.perf_counter() - t0, 4), "charged_seconds": round(charger.charged, 4)}


def _regret(b: Outcome, best: Outcome) -> float:
    """Best-so-far regret on [0, 1]: 1 below the best success probability, else relative true cost."""
    if b.success_probability < best.success_probability - 1e-3:
        return 1.0
    return min(1.0, (b.expected_true_cost - best.expected_true_cost) / max(abs(best.expected_true_cost), 1e-12))


def oracle(table: OutcomeTable) -> dict[str, Any]:
    """The ceiling: one evaluation that hits the target, costing a target point's median recorded cost."""
    outcomes = table.outcomes()
    best = best_outcome(outcomes)
    cost = table.columns["cost"]
    out: dict[str, Any] = {"evals": {}, "seconds": {}, "targets": {}}
    for eps in EPSILONS:
        rows = [i for i, o in enumerate(outcomes) if within(o, best, eps)]
        out["targets"][str(eps)] = len(rows)
        out["evals"][str(eps)] = 1
        out["seconds"][str(eps)] = round(float(np.median(cost[rows])), 5)
    return out



def maze_runs(job: tuple[Maze, Site, OutcomeTable, Sequence[str], int, dict[str, Any] | None, DesignSpace]
              ) -> dict[str, Any]:
    """Every strategy and seed on one maze's exhaustive ground truth, ``(maze, site, table,
    strategies, seeds, model as a dict or None, space)``, the oracle, and the model's Kendall tau."""
    from threadpoolctl import threadpool_limits

    from mazeplan.tune.ordinal import build_candidates
    from mazeplan.tune.ordinal.ranking import mean_kendall_tau, ranking_levels, regret_levels

    maze, site, table, strategies, seeds, model_dict, space = job
    scenario = site.scenario(maze)
    model = TunerModel.from_dict(model_dict) if model_dict else None
    out: dict[str, Any] = {"maze": maze.name, "site": site.to_dict(), "runs": {}, "caps": {}, "strategy_seconds": {}}
    with threadpool_limits(1):
        for s in strategies:
            cap = CAPS.get(s, space.size)
            t0 = time.perf_counter()
            out["runs"][s] = [run_one(scenario, table, space, s, seed, model, cap, BATCH)
                              for seed in ([0] if s == "grid" else range(seeds))]
            out["strategy_seconds"][s] = round(time.perf_counter() - t0, 2)
            out["caps"][s] = cap
        out["oracle"] = oracle(table)
        if model is not None:
            c = build_candidates(space, model, scenario)
            scores = c.scores(model.design_weights(maze)).astype(float)[table.indices]
            outcomes = table.outcomes()
            out["kendall_tau"] = round(mean_kendall_tau(scores, ranking_levels(outcomes)), 4)
            out["kendall_tau_regret_levels"] = round(mean_kendall_tau(scores, regret_levels(outcomes)), 4)
    return out
