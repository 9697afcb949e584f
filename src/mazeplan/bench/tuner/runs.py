"""One strategy run of the tuner benchmark on a maze's ground truth, and the summary over runs.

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
import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mazeplan.bench.tuner.truth import LookupEvaluator, Table
from mazeplan.tune.ordinal.model import TunerModel
from mazeplan.tune.outcome import Outcome, best_outcome, within
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import DesignSpace, Point
from mazeplan.tune.strategies import make_strategy
from mazeplan.tune.study import FrozenTrial, create_study

#: Targets: within 1 %, 0.1 % and 0 of the best outcome.
EPSILONS = (0.01, 0.001, 0.0)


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


def run_one(scenario: Scenario, table: Table, space: DesignSpace, strategy: str, seed: int,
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


def oracle(table: Table) -> dict[str, Any]:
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


def _median(values: Sequence[float | None], cap: float) -> tuple[float, bool]:
    """Median with censored runs (None) counted as ``cap``; whether the median itself is censored."""
    xs = sorted(cap if v is None else v for v in values)
    return float(np.median(xs)), sum(v is None for v in values) >= len(values) / 2


def geo(ratios: Sequence[float]) -> dict[str, Any]:
    """Geometric mean, peak and worst of per-maze ratios."""
    return {"geomean": round(math.exp(float(np.mean(np.log(ratios)))), 3), "peak": round(max(ratios), 3),
            "worst": round(min(ratios), 3), "per_maze": [round(r, 3) for r in ratios]}


def summarise(per_maze: list[dict[str, Any]], groups: Mapping[str, Sequence[str]]) -> dict[str, Any]:
    """Medians per maze and strategy; speedups of each strategy over random and TPE and of the oracle
    over random, per group of mazes, with geometric means and peaks: ``speedup`` in evaluations,
    ``speedup_seconds`` in wall-clock seconds (group -> comparison -> eps -> figures)."""
    summary: dict[str, Any] = {"mazes": {}, "speedup": {}, "speedup_seconds": {}}
    for m in per_maze:
        row: dict[str, Any] = {"targets": m["oracle"]["targets"]}
        for s, runs in m["runs"].items():
            row[s] = {}
            for e in map(str, EPSILONS):
                evals, censored = _median([r["evals"][e] for r in runs], m["caps"][s])
                secs, _ = _median([r["seconds"][e] for r in runs], math.inf)
                row[s][e] = {"median_evals": evals, "censored": censored,
                             "median_seconds": None if math.isinf(secs) else round(secs, 5)}
        row["oracle"] = {e: {"median_evals": 1.0, "censored": False, "median_seconds": m["oracle"]["seconds"][e]}
                         for e in map(str, EPSILONS)}
        summary["mazes"][m["maze"]] = row
    strategies = [*per_maze[0]["runs"], "oracle"]
    pairs = [(s, b) for s in strategies for b in ("random", "tpe")
             if s != b and b in per_maze[0]["runs"] and not (s == "oracle" and b != "random")]
    for group, names in groups.items():
        rows = [summary["mazes"][n] for n in names]
        for out_key, key in (("speedup", "median_evals"), ("speedup_seconds", "median_seconds")):
            out: dict[str, Any] = {}
            for s, base in pairs:
                for e in map(str, EPSILONS):
                    if rows and all(r[base][e][key] is not None and r[s][e][key] is not None for r in rows):
                        out.setdefault(f"{s}_vs_{base}", {})[e] = geo([r[base][e][key] / r[s][e][key] for r in rows])
            summary[out_key][group] = out
    return summary
