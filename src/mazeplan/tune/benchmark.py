"""The tuner benchmark (``mazeplan bench-tuner``; ``mazeplan bench tuner`` once that exists).

1. Tables (cached under ``benchmarks/tuner/``): every point of the default space on each
   held-out test and out-of-distribution maze (the ground truth), 1000 random points on each
   training maze.
2. The ranking model is trained on the training tables (cost reported separately).
3. Each strategy, ``seeds`` seeds, on each held-out maze, answered from the ground truth: the
   real evaluations (planner solves; cache hits excluded) until the best-so-far point is within
   eps = 1 %, 0.1 % and 0 of the best, and the wall time to get there (tuner overhead measured,
   plus the recorded cost of each evaluation). Runs stop at the exact best or at a cap.
4. Speedup = median evaluations of random / median evaluations of the strategy; geometric mean
   and peak over mazes, beside the paper's 1.48x / 1.82x.
"""

from __future__ import annotations

import contextlib
import json
import math
import time
import zlib
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

from mazeplan.errors import MazeplanError
from mazeplan.maze import Maze
from mazeplan.tune.groundtruth import LookupEvaluator, Table, evaluate_table
from mazeplan.tune.model import TrainingMaze, TunerModel, train_model
from mazeplan.tune.outcome import best_outcome, within
from mazeplan.tune.ranking import mean_kendall_tau, ranking_levels, regret_levels
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import DesignSpace, default_space
from mazeplan.tune.strategies import make_strategy
from mazeplan.tune.study import Study, Trial

EPSILONS = (0.01, 0.001, 0.0)
PAPER = {"mean": 1.48, "peak": 1.82}
CAPS = {"tpe": 200}
TRAINING_POINTS = 1000
#: Format tag of the compact record (:func:`record`) shipped as package data.
RECORD_FORMAT = "mazeplan-tuner-benchmark/1"
#: The shipped record, in the package's data folder (what ``mazeplan paper --quick`` shows).
RECORD_FILE = "tuner_benchmark.json"


class _StopError(Exception):
    pass


def table_path(cache: Path, kind: str, maze: Maze) -> Path:
    """Where a maze's table is cached."""
    return cache / kind / f"{maze.name}.json.gz"


def _table_job(job: tuple[str, Maze, str]) -> tuple[str, float]:
    kind, maze, cache = job
    space = default_space()
    path = table_path(Path(cache), kind, maze)
    if path.is_file():
        return maze.name, Table.load(path).seconds
    idx = None
    if kind == "training":
        rng = np.random.default_rng([7, zlib.crc32(maze.name.encode())])
        idx = np.sort(rng.permutation(space.size)[:TRAINING_POINTS])
    table = evaluate_table(maze, space, None if idx is None else idx.tolist())
    table.save(path)
    return maze.name, table.seconds


def build_tables(cache: Path, workers: int = 2) -> dict[str, float]:
    """Compute the missing tables (one maze per worker); maze name -> seconds it took (one core)."""
    from mazeplan.tune import suites

    jobs = ([("ground_truth", m, str(cache)) for m in suites.test_mazes() + suites.ood_mazes()]
            + [("training", m, str(cache)) for m in suites.training_mazes()])
    with ProcessPoolExecutor(workers) as pool:
        return dict(pool.map(_table_job, jobs))


def training_data(cache: Path) -> list[TrainingMaze]:
    """The training suite's sampled tables."""
    from mazeplan.tune import suites

    space = default_space()
    out = []
    for m in suites.training_mazes():
        t = Table.load(table_path(cache, "training", m))
        out.append(TrainingMaze(m, [space.point_at(int(i)) for i in t.indices], t.outcomes()))
    return out


def run_one(maze: Maze, table: Table, space: DesignSpace, strategy: str, seed: int, model: TunerModel | None,
            cap: int) -> dict[str, Any]:
    """One strategy run on a ground-truth table: evaluations and seconds to each target, and the regret curve."""
    outcomes = table.outcomes()
    best = best_outcome(outcomes)
    lookup = LookupEvaluator(table, space)
    strat = make_strategy(strategy, model=model) if strategy == "ordinal" else make_strategy(strategy)
    hit: dict[float, tuple[int, float]] = {}
    regret: list[float] = []
    times: list[float] = []
    state: dict[str, Any] = {"evals": 0, "eval_s": 0.0, "best": None}
    t0 = time.perf_counter()

    def on_trial(trial: Trial) -> None:
        if not trial.cache_hit:
            state["evals"] += 1  # type: ignore[operator]
            state["eval_s"] += lookup.eval_seconds(trial.point)  # type: ignore[operator]
        cur = state["best"]
        o = trial.outcome
        if cur is None or best_outcome([cur, o]) is o:  # type: ignore[list-item]
            state["best"] = o
        b = state["best"]
        if not trial.cache_hit:
            times.append(round(time.perf_counter() - t0 + float(state["eval_s"]), 5))  # type: ignore[arg-type]
            if b.success_probability < best.success_probability - 1e-3:  # type: ignore[union-attr]
                regret.append(1.0)
            else:
                regret.append(min(1.0, (b.expected_true_cost - best.expected_true_cost)  # type: ignore[union-attr]
                                  / max(abs(best.expected_true_cost), 1e-12)))
        for eps in EPSILONS:
            if eps not in hit and within(b, best, eps):  # type: ignore[arg-type]
                hit[eps] = (int(state["evals"]), time.perf_counter() - t0 + float(state["eval_s"]))  # type: ignore
        if 0.0 in hit:
            raise _StopError

    study = Study(Scenario.default(maze), space, strat, seed=seed, evaluator=lookup, batch=1)
    with contextlib.suppress(_StopError):
        study.run(budget=cap, on_trial=on_trial)
    return {"evals": {str(e): hit[e][0] if e in hit else None for e in EPSILONS},
            "seconds": {str(e): round(hit[e][1], 4) if e in hit else None for e in EPSILONS},
            "regret": [round(r, 5) for r in regret], "times": times}


def _maze_job(job: tuple[Maze, str, Sequence[str], int, dict[str, Any] | None]) -> dict[str, Any]:
    maze, cache, strategies, seeds, model_dict = job
    space = default_space()
    table = Table.load(table_path(Path(cache), "ground_truth", maze))
    model = TunerModel.from_dict(model_dict) if model_dict else None
    out: dict[str, Any] = {"maze": maze.name, "runs": {}}
    for s in strategies:
        cap = CAPS.get(s, space.size)
        seed_list = [0] if s == "grid" else list(range(seeds))
        t0 = time.perf_counter()
        out["runs"][s] = [run_one(maze, table, space, s, seed, model, cap) for seed in seed_list]
        out.setdefault("strategy_seconds", {})[s] = round(time.perf_counter() - t0, 2)
        out["cap_" + s] = cap
    outcomes = table.outcomes()
    best = best_outcome(outcomes)
    out["points"] = len(outcomes)
    out["targets"] = {str(e): int(sum(within(o, best, e) for o in outcomes)) for e in EPSILONS}
    out["best_cost"] = best.expected_true_cost
    out["best_success"] = best.success_probability
    out["ground_truth_seconds"] = table.seconds
    if model is not None:
        scores = model.scores(maze, [space.point_at(int(i)) for i in table.indices])
        out["kendall_tau"] = round(mean_kendall_tau(scores, ranking_levels(outcomes)), 4)
        out["kendall_tau_regret_levels"] = round(mean_kendall_tau(scores, regret_levels(outcomes)), 4)
    return out


def _median(values: list[int | None], cap: int) -> tuple[float, bool]:
    """Median with censored runs (None) counted as ``cap``; whether the median itself is censored."""
    xs = sorted(cap if v is None else v for v in values)
    med = float(np.median(xs))
    return med, sum(v is None for v in values) >= len(values) / 2


def summarise(per_maze: list[dict[str, Any]], test_names: Sequence[str], ood_names: Sequence[str]) -> dict[str, Any]:
    """Medians per maze, speedups over random and TPE, geometric means and peaks."""
    summary: dict[str, Any] = {"paper": PAPER, "mazes": {}, "speedup": {}}
    for m in per_maze:
        row: dict[str, Any] = {"targets": m["targets"]}
        for s, runs in m["runs"].items():
            cap = m["cap_" + s]
            row[s] = {}
            for e in map(str, EPSILONS):
                med, censored = _median([r["evals"][e] for r in runs], cap)
                secs = [r["seconds"][e] for r in runs if r["seconds"][e] is not None]
                row[s][e] = {"median_evals": med, "censored": censored,
                             "median_seconds": float(np.median(secs)) if secs else None}
        summary["mazes"][m["maze"]] = row
    for group, names in (("test", test_names), ("ood", ood_names)):
        out: dict[str, Any] = {}
        strategies = [s for s in per_maze[0]["runs"] if s != "random"]
        for s in strategies:
            for base in ("random", "tpe"):
                if s == base:
                    continue
                for e in map(str, EPSILONS):
                    ratios = [summary["mazes"][n][base][e]["median_evals"] / summary["mazes"][n][s][e]["median_evals"]
                              for n in names]
                    out.setdefault(f"{s}_vs_{base}", {})[e] = {
                        "geomean": round(math.exp(float(np.mean(np.log(ratios)))), 3),
                        "peak": round(max(ratios), 3), "worst": round(min(ratios), 3),
                        "per_maze": [round(r, 3) for r in ratios]}
        # the ceiling: a strategy that always hits the target with its first evaluation
        for e in map(str, EPSILONS):
            ratios = [summary["mazes"][n]["random"][e]["median_evals"] for n in names]
            out.setdefault("oracle_vs_random", {})[e] = {
                "geomean": round(math.exp(float(np.mean(np.log(ratios)))), 3), "peak": round(max(ratios), 3),
                "worst": round(min(ratios), 3), "per_maze": [round(r, 3) for r in ratios]}
        summary["speedup"][group] = out
    for group, names in (("test", test_names), ("ood", ood_names)):
        for key in ("kendall_tau", "kendall_tau_regret_levels"):
            taus = [m[key] for m in per_maze if key in m and m["maze"] in names]
            summary[f"{key}_{group}_mean"] = round(float(np.mean(taus)), 4) if taus else None
    return summary


def record(result: dict[str, Any], points: int = 80) -> dict[str, Any]:
    """The compact record of a benchmark result: its summary and the thinned anytime curves,
    without the per-seed runs (what the paper report shows; tens of kB instead of megabytes)."""
    from mazeplan.plot.curves import benchmark_curves

    keep = ("command", "space_points", "seeds", "epsilons", "caps", "ground_truth", "training", "summary", "test",
            "ood", "seconds")
    return {"format": RECORD_FORMAT, **{k: result[k] for k in keep if k in result},
            "curves": benchmark_curves(result["per_maze"], points)}


def load_record(source: str | Path | None = None) -> dict[str, Any]:
    """A compact record (:func:`record`): the one shipped in the package unless ``source`` is a file."""
    from importlib import resources

    if source is None:
        ref = resources.files("mazeplan") / "data" / RECORD_FILE
        text, where = (ref.read_text() if ref.is_file() else ""), f"mazeplan/data/{RECORD_FILE}"
    else:
        text, where = (Path(source).read_text() if Path(source).is_file() else ""), str(source)
    if not text:
        raise MazeplanError(f"{where}: no recorded tuner benchmark; run 'mazeplan bench tuner --write-record PATH'")
    data = json.loads(text)
    if not isinstance(data, dict) or data.get("format") != RECORD_FORMAT:
        raise MazeplanError(f"{where}: not a tuner benchmark record (expected format {RECORD_FORMAT!r})")
    return data


def run_benchmark(cache: Path = Path("benchmarks/tuner"), out: Path = Path("benchmarks/results/tuner.json"),
                  seeds: int = 20, workers: int = 2, strategies: Sequence[str] = ("random", "grid", "tpe", "ordinal"),
                  model_out: Path | None = None, progress: bool = True,
                  record_out: Path | None = None) -> dict[str, Any]:
    """Build the tables, train, run every strategy, write the JSON (and the compact record to
    ``record_out``) and the curves."""
    from mazeplan.tune import suites

    def say(msg: str) -> None:
        if progress:
            print(msg, flush=True)

    t0 = time.perf_counter()
    table_seconds = build_tables(cache, workers)
    say(f"tables ready ({time.perf_counter() - t0:.1f} s now; one-core seconds when built: "
        f"{sum(table_seconds.values()):.0f})")
    t1 = time.perf_counter()
    data = training_data(cache)
    model = train_model(data, default_space())
    train_seconds = time.perf_counter() - t1
    training_eval_seconds = sum(table_seconds[d.maze.name] for d in data)
    model.info["training_evaluations"] = sum(len(d.points) for d in data)
    model.info["training_evaluation_seconds"] = round(training_eval_seconds, 1)
    if model_out:
        model.save(model_out)
    say(f"model trained in {train_seconds:.1f} s, C = {model.C}, CV tau {model.info['cv_kendall_tau']}")
    test, ood = suites.test_mazes(), suites.ood_mazes()
    jobs = [(m, str(cache), list(strategies), seeds, model.to_dict()) for m in test + ood]
    with ProcessPoolExecutor(workers) as pool:
        per_maze = []
        for r in pool.map(_maze_job, jobs):
            say(f"  {r['maze']}: targets {r['targets']}, {r['strategy_seconds']}")
            per_maze.append(r)
    summary = summarise(per_maze, [m.name for m in test], [m.name for m in ood])
    gt_names = [m.name for m in test + ood]
    result = {
        "command": "mazeplan bench-tuner",
        "space_points": default_space().size, "seeds": seeds, "epsilons": list(EPSILONS), "caps": CAPS,
        "ground_truth": {"mazes": len(gt_names), "one_core_seconds": round(sum(table_seconds[n] for n in gt_names), 1)},
        "training": {"mazes": len(data), "evaluations": model.info["training_evaluations"],
                     "evaluation_one_core_seconds": round(training_eval_seconds, 1),
                     "fit_seconds": round(train_seconds, 2), "C": model.C,
                     "cv_kendall_tau": model.info["cv_kendall_tau"]},
        "summary": summary, "test": [m.name for m in test], "ood": [m.name for m in ood], "per_maze": per_maze,
        "seconds": round(time.perf_counter() - t0, 1),
    }
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(result, indent=1))
    compact = record(result)
    if record_out:
        record_out.write_text(json.dumps(compact, separators=(",", ":")))
    try:
        from mazeplan.plot.curves import save_regret_figures

        save_regret_figures(compact["curves"], out.parent, compact["test"], compact["ood"])
    except ImportError:  # matplotlib missing
        pass
    return result


def markdown_table(result: dict[str, Any]) -> str:
    """The README table of a benchmark result."""
    s = result["summary"]["speedup"]
    lines = ["| speedup (median evaluations, 20 seeds) | eps | geo. mean | peak | worst |", "|---|---|---|---|---|"]
    for group in ("test", "ood"):
        for name, by_eps in s[group].items():
            for e, v in by_eps.items():
                lines.append(f"| {group}: {name.replace('_', ' ')} | {float(e):g} | {v['geomean']}x | {v['peak']}x "
                             f"| {v['worst']}x |")
    lines.append(f"| paper (ordinal vs heuristics) | | {PAPER['mean']}x | {PAPER['peak']}x | |")
    summ = result["summary"]
    taus = ", ".join(f"{g} {summ.get(f'kendall_tau_{g}_mean')} "
                     f"(regret levels {summ.get(f'kendall_tau_regret_levels_{g}_mean')})" for g in ("test", "ood"))
    lines.append("")
    lines.append(f"Kendall tau of the model's scores against the true ranking: {taus}; cross-validated on the "
                 f"training mazes (C -> tau): {result['training']['cv_kendall_tau']}, C = {result['training']['C']}.")
    lines.append("oracle: a strategy whose first evaluation always hits the target (the most any strategy can get).")
    return "\n".join(lines)
