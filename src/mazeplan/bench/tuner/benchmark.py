"""The ``tuner`` suite (``mazeplan bench tuner``): how fast each strategy finds a near-best design.

1. The suites are chosen from ground truth alone (:mod:`mazeplan.bench.tuner.select`, the rules
   of ``benchmarks/tuner/RULES.md``); their tables are cached under ``--cache``.
2. The ranking model is trained on the training suite's tables (its cost reported apart).
3. Each strategy, ``--seeds`` seeds, on each test and out-of-distribution maze, answered from the
   exhaustive ground truth (:mod:`mazeplan.bench.tuner.runs`): evaluations and wall-clock seconds
   to within eps = 1 %, 0.1 % and 0 of the best, beside the oracle ceiling.
4. The result JSON (per run: evaluations and seconds to each target; the anytime curves thinned,
   the raw per-evaluation traces dropped), its compact record (``--write-record``, shipped as package data), the
   anytime curves and the tables.

Run it under ``flock /tmp/mazeplan-bench.lock`` when the seconds are to be reported.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

from mazeplan.bench.tuner.report import markdown_table, per_maze_table, record, slim
from mazeplan.bench.tuner.runs import EPSILONS, oracle, run_one, summarise
from mazeplan.bench.tuner.select import chosen, screen_indices, select_all, table_path, taken
from mazeplan.bench.tuner.suites import Site
from mazeplan.bench.tuner.truth import Table
from mazeplan.limits import check_count
from mazeplan.maze import Maze
from mazeplan.provenance import source_commit, source_tree
from mazeplan.tune.ordinal.model import TrainingMaze, TunerModel, train_model
from mazeplan.tune.space import DesignSpace, default_space
from mazeplan.tune.strategies import STRATEGY_NAMES

#: The strategies run, in table order.
STRATEGIES = ("random", *(name for name in STRATEGY_NAMES if name != "random"))
#: Caps on real evaluations (RULES.md); the others may search the whole space.
CAPS = {"tpe": 400, "tpe_mv": 400, "smac": 400, "qmc": 2000}
#: Points per ask.
BATCH = 8


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The suite's options."""
    p.add_argument("--seeds", type=int, default=20, help="seeds per strategy and maze (default 20)")
    p.add_argument("--workers", type=int, default=2, help="worker processes (default 2)")
    p.add_argument("--strategies", nargs="+", default=list(STRATEGIES), help=f"default: {' '.join(STRATEGIES)}")
    p.add_argument("--cache", default="benchmarks/tuner", help="ground-truth cache folder, read and written "
                   "(default benchmarks/tuner, relative to the current folder)")
    p.add_argument("--out", default="benchmarks/results/tuner.json", help="result JSON, tables and curves beside it "
                   "(default benchmarks/results/tuner.json, relative to the current folder)")
    p.add_argument("--write-model", metavar="PATH", help="also save the trained model there")
    p.add_argument("--write-record", metavar="PATH", help="also save the compact record (summary and curves, "
                   "what 'mazeplan paper --quick' shows) there")


def run(args: argparse.Namespace) -> int:
    """Run the benchmark, print its tables; the exit code."""
    from mazeplan.errors import MazeplanError

    for name in ("seeds", "workers"):
        check_count(f"--{name}", getattr(args, name))
    unknown = set(args.strategies) - set(STRATEGIES)
    if unknown:
        raise MazeplanError(f"unknown strategies {sorted(unknown)}; expected some of {', '.join(STRATEGIES)}")
    result = run_benchmark(Path(args.cache), Path(args.out), args.seeds, args.workers, args.strategies,
                           Path(args.write_model) if args.write_model else None,
                           Path(args.write_record) if args.write_record else None)
    print(markdown_table(result))
    print(f"wrote {args.out} in {result['seconds']} s")
    return 0


def training_data(cache: Path, space: DesignSpace, table: str = "screen") -> list[TrainingMaze]:
    """The training suite's tables as training data: the screening samples, or (``table="full"``)
    the exhaustive tables."""
    idx = screen_indices(space)
    out = []
    for maze, site in chosen(cache, "training"):
        t = Table.load(table_path(cache, "training", maze, table))
        assert table != "screen" or list(t.indices) == list(idx)
        out.append(TrainingMaze(maze, [space.point_at(int(i)) for i in t.indices], t.outcomes(), site.scenario(maze)))
    return out


def maze_job(job: tuple[Maze, Site, Table, Sequence[str], int, dict[str, Any] | None]) -> dict[str, Any]:
    """Every strategy and seed on one maze's exhaustive ground truth, the oracle, and the model's Kendall tau."""
    from threadpoolctl import threadpool_limits

    from mazeplan.tune.ordinal import build_candidates
    from mazeplan.tune.ordinal.ranking import mean_kendall_tau, ranking_levels, regret_levels

    maze, site, table, strategies, seeds, model_dict = job
    space = default_space()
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


def run_benchmark(cache: Path, out: Path, seeds: int = 20, workers: int = 2,
                  strategies: Sequence[str] = STRATEGIES, model_out: Path | None = None,
                  record_out: Path | None = None, progress: bool = True) -> dict[str, Any]:
    """Choose the suites, train, run every strategy, write the JSON, the record, the tables and the curves."""

    def say(msg: str) -> None:
        if progress:
            print(msg, flush=True)

    t0 = time.perf_counter()
    commit, tree = source_commit(), source_tree()  # before this run writes its model and record into the checkout
    space = default_space()
    selection = select_all(cache, workers, say=say)
    say(f"suites ready ({time.perf_counter() - t0:.1f} s)")
    data = training_data(cache, space)
    t1 = time.perf_counter()
    model = train_model(data, space)
    fit_seconds = time.perf_counter() - t1
    training_cost = sum(Table.load(table_path(cache, "training", d.maze, "screen")).seconds for d in data)
    model.info.update({"training_evaluations": sum(len(d.points) for d in data),
                       "training_evaluation_seconds": round(training_cost, 1)})
    if model_out:
        model.save(model_out)
    say(f"model trained in {fit_seconds:.1f} s, C = {model.C}, CV tau {model.info['cv_kendall_tau']}")
    groups = {g: chosen(cache, g) for g in ("test", "ood")}
    tables = {g: [Table.load(table_path(cache, g, m, "full")) for m, _ in ms] for g, ms in groups.items()}
    jobs = [(m, s, t, list(strategies), seeds, model.to_dict())
            for g in ("test", "ood") for (m, s), t in zip(groups[g], tables[g])]
    per_maze = []
    with ProcessPoolExecutor(workers) as pool:
        for r in pool.map(maze_job, jobs):
            say(f"  {r['maze']}: {r['strategy_seconds']}")
            per_maze.append(r)
    names = {g: [m.name for m, _ in ms] for g, ms in groups.items()}
    summary = summarise(per_maze, names)
    for g in ("test", "ood"):
        for key in ("kendall_tau", "kendall_tau_regret_levels"):
            taus = [m[key] for m in per_maze if key in m and m["maze"] in names[g]]
            summary[f"{key}_{g}_mean"] = round(sum(taus) / len(taus), 4) if taus else None
    result = {
        "command": " ".join(["mazeplan", "bench", "tuner", *sys.argv[3:]]) if sys.argv[1:3] == ["bench", "tuner"]
        else "mazeplan bench tuner",
        "commit": commit, "tree": tree,
        "space_points": space.size, "seeds": seeds, "batch": BATCH, "epsilons": list(EPSILONS), "caps": CAPS,
        "ground_truth": {"mazes": sum(len(t) for t in tables.values()),
                         "one_core_seconds": round(sum(t.seconds for ts in tables.values() for t in ts), 1)},
        "training": {"mazes": len(data), "evaluations": model.info["training_evaluations"],
                     "evaluation_one_core_seconds": round(training_cost, 1), "fit_seconds": round(fit_seconds, 2),
                     "C": model.C, "cv_kendall_tau": model.info["cv_kendall_tau"]},
        "suites": {g: [{k: r[k] for k in ("maze", "kind", "seed", "site", "exhaustive", "screen") if k in r}
                       for r in taken(cache, g)] for g in selection},
        "summary": summary, "test": names["test"], "ood": names["ood"], "per_maze": per_maze,
        "seconds": round(time.perf_counter() - t0, 1),
    }
    slim(result)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(result, indent=1))
    compact = record(result)
    if record_out:
        record_out.write_text(json.dumps(compact, separators=(",", ":")))
    (out.with_suffix(".md")).write_text(f"{result['command']}\n\n{markdown_table(result)}\n\n"
                                        + "\n\n".join(f"eps = {float(e):g}:\n\n{per_maze_table(result, str(e))}"
                                                      for e in EPSILONS) + "\n")
    try:
        from mazeplan.plot.curves import save_regret_figures

        save_regret_figures(compact["curves"], out.parent, names["test"], names["ood"])
    except ImportError:  # matplotlib missing
        pass
    return result
