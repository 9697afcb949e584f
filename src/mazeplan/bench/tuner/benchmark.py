"""The tuner benchmark (``mazeplan bench tuner``): how fast each strategy finds a near-best design,
on the drawn suites of ``benchmarks/tuner/RULES.md`` (its second rule), every drawn maze kept.

1. Every suite's tables are computed or read from ``--cache`` (:mod:`mazeplan.bench.tuner.drawn`).
2. The model is trained on the training suite alone (its screening samples), or read
   (``--read-model``: ``make bench-tuner`` reads the shipped one).
3. Each strategy, ``--seeds`` seeds (``--peer-seeds`` for the costly peers), on each maze of the
   suites asked for, answered from the exhaustive ground truth
   (:func:`mazeplan.bench.tuner.runs.maze_runs`).
4. The figures (:mod:`mazeplan.bench.tuner.summary`), the result JSON and its tables, the ECDF
   figures, and on request the model and the compact record (:mod:`mazeplan.bench.tuner.record`).

The first rule's suites and runs are kept as data (:mod:`mazeplan.bench.tuner.first_rule`).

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

from mazeplan.bench.tuner.drawn import build_suite, suite_tables
from mazeplan.bench.tuner.record import record, slim
from mazeplan.bench.tuner.runs import BATCH, CAPS, EPSILONS, maze_runs
from mazeplan.bench.tuner.smac_peer import SMACSearch
from mazeplan.bench.tuner.summary import drawn_summary, maze_table, summarise, summary_table
from mazeplan.bench.tuner.truth import training_maze
from mazeplan.provenance import source_commit, source_tree
from mazeplan.tune.ordinal.model import TrainingMaze, TunerModel, train_model
from mazeplan.tune.space import DesignSpace, default_space
from mazeplan.tune.strategies import register
from mazeplan.tune.strategies.tpe import TPESearch

#: Optuna's TPE with a joint density over the knobs (the peer's best settings tried).
register("tpe_mv", lambda: TPESearch(multivariate=True, group=True))
#: SMAC3's random-forest optimiser (an optional install; run only when asked for).
register("smac", SMACSearch)
#: The strategies run by default, in table order (``tpe_mv``: Optuna TPE, ``multivariate=True, group=True``).
STRATEGIES = ("random", "grid", "qmc", "tpe", "tpe_mv", "ordinal")
#: Strategies run only when named in ``--strategies``.
OPTIONAL = ("smac",)
#: Strategies run with fewer seeds (``--peer-seeds``, RULES.md): their asks are the costly ones.
COSTLY = ("qmc", "tpe", "tpe_mv", "smac")
#: The suites searched (``large`` only on request: its tables cost minutes each).
SEARCHED = ("test", "ood")
#: The rule a result names (:func:`~mazeplan.bench.tuner.record.rule_of`).
RULE = "the drawn suites of benchmarks/tuner/RULES.md (its second rule), with the model trained on its training suite"


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The suite's options."""
    p.add_argument("--seeds", type=int, default=30, help="seeds per strategy and maze (default 30)")
    p.add_argument("--peer-seeds", type=int, default=10, help=f"seeds for {', '.join(COSTLY)} (default 10)")
    p.add_argument("--workers", type=int, default=2, help="worker processes (default 2)")
    p.add_argument("--strategies", nargs="+", default=list(STRATEGIES),
                   help=f"default: {' '.join(STRATEGIES)}; also {' '.join(OPTIONAL)}")
    p.add_argument("--suites", nargs="+", default=list(SEARCHED), choices=("test", "ood", "large"),
                   help="suites searched (default: test ood)")
    p.add_argument("--cache", default="benchmarks/tuner/v2", help="ground-truth cache folder, read and written "
                   "(default benchmarks/tuner/v2, relative to the current folder)")
    p.add_argument("--out", default="benchmarks/results/tuner.json", help="result JSON, tables and figures beside "
                   "it (default benchmarks/results/tuner.json, relative to the current folder)")
    p.add_argument("--write-model", metavar="PATH", help="also save the trained model there")
    p.add_argument("--read-model", metavar="PATH", help="use this model (saved by --write-model on the same "
                   "training suite) instead of training one")
    p.add_argument("--write-record", metavar="PATH", help="also save the compact record there")
    p.add_argument("--cached-only", action="store_true", help="search only the mazes whose tables are cached, "
                   "computing none (a partial run, recorded as such)")
    p.add_argument("--runs-cache", metavar="DIR", help="keep each maze's runs there and read them back "
                   "(resumes an interrupted run)")


def run(args: argparse.Namespace) -> int:
    """Run the benchmark, print its tables; the exit code."""
    from mazeplan.errors import MazeplanError

    for name in ("seeds", "peer_seeds", "workers"):
        if getattr(args, name) < 1:
            raise MazeplanError(f"--{name.replace('_', '-')} must be a positive number, got {getattr(args, name)}")
    unknown = set(args.strategies) - set(STRATEGIES) - set(OPTIONAL)
    if unknown:
        raise MazeplanError(f"unknown strategies {sorted(unknown)}; expected some of "
                            f"{', '.join(STRATEGIES + OPTIONAL)}")
    out = Path(args.out)
    if out.suffix != ".json":
        raise MazeplanError(f"--out {out}: expected a .json file (its tables and figures are written beside it)")
    result = run_benchmark(Path(args.cache), out, args.seeds, args.peer_seeds, args.workers, args.strategies,
                           args.suites, Path(args.write_model) if args.write_model else None,
                           Path(args.write_record) if args.write_record else None, cached_only=args.cached_only,
                           runs_cache=Path(args.runs_cache) if args.runs_cache else None,
                           model=TunerModel.load(args.read_model) if args.read_model else None)
    print(summary_table(result["drawn"]))
    print(f"wrote {out} in {result['seconds']} s")
    return 0


def training_data(cache: Path, space: DesignSpace) -> list[TrainingMaze]:
    """The drawn training suite's screening samples as training data."""
    return [training_maze(m, s, t, space) for m, s, t in suite_tables("training", cache)]


def benchmark_job(job: tuple[Any, ...]) -> dict[str, Any]:
    """:func:`~mazeplan.bench.tuner.runs.maze_runs` in a worker that has this module's strategies registered."""
    return maze_runs(job)  # type: ignore[arg-type]


def cached_jobs(jobs: Sequence[tuple[Any, ...]], workers: int, folder: Path | None) -> list[dict[str, Any]]:
    """:func:`benchmark_job` of every job, in order, in ``workers`` processes; with ``folder``, each
    result is kept there as JSON and read back instead of rerun (the key: maze, strategies, seeds
    and a digest of the model)."""
    import hashlib

    def path(job: tuple[Any, ...]) -> Path | None:
        if folder is None:
            return None
        maze, _, _, group, n, model_dict, _ = job
        digest = hashlib.sha256(json.dumps(model_dict, sort_keys=True).encode()).hexdigest()[:12]
        return folder / f"{maze.name}.{'+'.join(group)}.{n}.{digest}.json"

    paths = [path(j) for j in jobs]
    kept = [p is not None and p.is_file() for p in paths]
    out = []
    with ProcessPoolExecutor(workers) as pool:
        fresh = pool.map(benchmark_job, [j for j, k in zip(jobs, kept) if not k])
        for p, k in zip(paths, kept):
            if k and p is not None:
                out.append(json.loads(p.read_text()))
                continue
            r = next(fresh)
            if p is not None:
                p.parent.mkdir(parents=True, exist_ok=True)
                p.write_text(json.dumps(r))
            out.append(r)
    return out


def run_benchmark(cache: Path, out: Path, seeds: int = 30, peer_seeds: int = 10, workers: int = 2,
                  strategies: Sequence[str] = STRATEGIES,
                  suites: Sequence[str] = SEARCHED, model_out: Path | None = None, record_out: Path | None = None,
                  progress: bool = True, cached_only: bool = False, runs_cache: Path | None = None,
                  model: TunerModel | None = None, space: DesignSpace | None = None) -> dict[str, Any]:
    """Build the tables, train, run every strategy, write the JSON, the tables and the figures.

    ``cached_only``: only the searched suites' mazes whose tables are cached (a partial run,
    recorded as such); ``runs_cache``: a folder where each maze's runs are kept and read back (same maze,
    strategies, seeds and model), so that an interrupted run resumes; ``model``: a model trained on
    the drawn training suite (the shipped one, or one saved by ``--write-model``), used instead of
    training one; ``space``: the design space (default :func:`~mazeplan.tune.space.default_space`, the
    model's).
    """

    def say(msg: str) -> None:
        if progress:
            print(msg, flush=True)

    t0 = time.perf_counter()
    commit, tree = source_commit(), source_tree()  # before this run writes its model and record into the checkout
    space = default_space() if space is None else space
    records = {s: build_suite(s, cache, workers, say, space, s != "training" and cached_only)
               for s in ("training", *suites)}
    if model is None:
        data = training_data(cache, space)
        model = train_model(data, space)
        model.info.update({"training_evaluations": sum(len(d.points) for d in data),
                           "training_evaluation_seconds": round(sum(r["figures"]["one_core_seconds"]
                                                                    for r in records["training"]), 1)})
    fit_seconds = float(model.info["fit_seconds"])
    if model_out:
        model.save(model_out)
    say(f"model trained in {fit_seconds:.1f} s on {len(model.info['mazes'])} mazes")
    cheap, costly = [s for s in strategies if s not in COSTLY], [s for s in strategies if s in COSTLY]
    jobs = [(m, s, t, group, n, model.to_dict(), space) for g in suites
            for m, s, t in suite_tables(g, cache, cached_only) for group, n in ((cheap, seeds), (costly, peer_seeds))
            if group]
    parts: dict[str, dict[str, Any]] = {}
    for r in cached_jobs(jobs, workers, runs_cache):
        say(f"  {r['maze']}: {r['strategy_seconds']}")
        if r["maze"] in parts:  # the same maze's other strategies: one record
            for key in ("runs", "caps", "strategy_seconds"):
                parts[r["maze"]][key].update(r[key])
        else:
            parts[r["maze"]] = r
    per_maze = [{**m, "runs": {s: m["runs"][s] for s in strategies}} for m in parts.values()]
    names = {g: [r["maze"] for r in records[g]] for g in suites}
    drawn = drawn_summary(per_maze, {g: records[g] for g in suites})
    result: dict[str, Any] = {
        "command": " ".join(["mazeplan", "bench", "tuner", *sys.argv[3:]])
        if sys.argv[1:3] == ["bench", "tuner"] else "mazeplan bench tuner",
        "commit": commit, "tree": tree, "rule": RULE,
        "partial": "only the mazes whose tables were cached" if cached_only else None,
        "space_points": space.size, "seeds": seeds, "peer_seeds": {s: peer_seeds for s in costly},
        "batch": BATCH, "epsilons": list(EPSILONS), "caps": CAPS,
        "ground_truth": {g: {"mazes": len(records[g]), "one_core_seconds": round(
            sum(r["figures"]["one_core_seconds"] for r in records[g]), 1)} for g in records},
        "training": {"mazes": len(model.info["mazes"]), "evaluations": model.info["training_evaluations"],
                     "fit_seconds": round(fit_seconds, 2), "C": model.C, "members": int(model.members.shape[0]),
                     "portfolio": model.portfolio},
        "suites": records, "summary": summarise(per_maze, names), "drawn": drawn,
        "test": names.get("test", []), "ood": names.get("ood", []), "per_maze": per_maze,
    }
    slim(result)
    result["seconds"] = round(time.perf_counter() - t0, 1)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(result, indent=1))
    out.with_suffix(".md").write_text(f"{result['command']} (commit {commit})\n\n{summary_table(drawn)}\n\n"
                                      f"Per maze, median evaluations to within 1 % of the best ({seeds} seeds):\n\n"
                                      f"{maze_table(drawn, {g: records[g] for g in suites})}\n")
    if record_out:
        record_out.write_text(json.dumps(record(result), separators=(",", ":")))
    try:
        from mazeplan.plot.curves import save_ecdf_figures

        save_ecdf_figures(drawn, out.parent / f"{out.stem}_ecdf.png")
    except ImportError:  # matplotlib missing
        pass
    return result
