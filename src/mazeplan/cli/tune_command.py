"""``mazeplan tune`` and ``mazeplan tune-train``."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

from mazeplan.cli.map_options import add_xy_options, load_endpoints
from mazeplan.cli.options import add_problem_options, whole
from mazeplan.cli.parser import defer
from mazeplan.errors import MazeplanError
from mazeplan.jsonfile import read_json


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add the tuner's subcommands."""
    p = sub.add_parser("tune", help="auto-tune the planner's reward design and discount on mazes")
    p.add_argument("mazes", nargs="+", metavar="MAZE", help="maze files (text, .json, Moving AI .map with --scen, "
                   "or a ROS map .yaml); the start and goal options below apply to every MAZE")
    p.add_argument("--strategy", default="ordinal", help="search strategy: ordinal (default, the shipped "
                   "ranking model), random, grid, tpe or qmc")
    p.add_argument("--budget", type=int, help="real evaluations per maze (default: grid the whole space; "
                   "others 50)")
    p.add_argument("--model", help="trained model (.json from tune-train; default: the shipped one)")
    defer(p, lambda q: q.add_argument("--scenario", help="true-world JSON: true_dynamics, reference, horizon ("
                                      f"{_default_world()})"))
    where = p.add_mutually_exclusive_group()
    where.add_argument("--storage", metavar="URL", help="Optuna storage to keep the study in (sqlite:///FILE); a "
                       "rerun resumes from it")
    where.add_argument("--store", metavar="FILE", help="short for --storage sqlite:///FILE")
    p.add_argument("--engine", choices=("local", "ray"), default="local", help="process pool (default) or Ray")
    p.add_argument("--address", help="Ray cluster address (with --engine ray)")
    p.add_argument("--workers", type=int, help="worker processes (default: in this process while a batch takes "
                   "under a second, then all cores)")
    p.add_argument("--batch", type=int, default=8, help="points proposed and solved together (default 8)")
    p.add_argument("--planner", choices=("fast", "paper"), default="fast",
                   help="fast: exact policy iteration, a batch in one solve (default); paper: the paper's PI")
    p.add_argument("--seed", type=whole(0), default=0, help="seed of the strategy (default 0)")
    p.add_argument("--json", action="store_true", help="print one JSON object per maze")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    add_xy_options(add_problem_options(p))
    p.set_defaults(handler=tune)

    t = sub.add_parser("tune-train", help="train the ordinal tuner's ranking model on mazes")
    t.add_argument("mazes", nargs="+", metavar="MAZE", help="training maze files (at least 2)")
    t.add_argument("-o", "--output", required=True, help="model file to write (.json)")
    t.add_argument("--points", type=int, default=600, help="random design points evaluated per maze (default 600)")
    defer(t, lambda q: q.add_argument("--scenario", help=f"true-world JSON ({_default_world()})"))
    t.add_argument("--seed", type=whole(0), default=0, help="seed of the point sample and the pair sample (default 0)")
    t.add_argument("--workers", type=int, help="worker processes (default: in this process while a chunk takes "
                   "under a second, then all cores)")
    t.add_argument("--no-progress", action="store_true", help="no progress bar")
    t.add_argument("--force", action="store_true", help="overwrite an existing -o file that is not a tuner model")
    t.set_defaults(handler=tune_train)


def _default_world() -> str:
    from mazeplan.tune.scenario import default_world_text

    return default_world_text()


def _load_scenario_data(path: str | None) -> dict[str, Any] | None:
    if not path:
        return None
    data = read_json(path, "the scenario")
    if not isinstance(data, dict):
        raise MazeplanError(f"{path}: a scenario must be a JSON object")
    return data


def _scenario(maze: Any, data: dict[str, Any] | None, source: str | None, planner: str = "fast") -> Any:
    from mazeplan.tune.scenario import scenario_from_dict

    return scenario_from_dict(data or {}, maze, source or "<scenario>", planner)


def _check_positive(name: str, value: int | None) -> None:
    from mazeplan.limits import check_count

    if value is not None:
        check_count(name, value)


def tune(args: argparse.Namespace) -> int:
    """Tune each maze; print a summary or JSON lines."""
    from mazeplan.tune.engines import make_engine
    from mazeplan.tune.ordinal.model import TunerModel, default_model
    from mazeplan.tune.space import default_space
    from mazeplan.tune.strategies import make_strategy
    from mazeplan.tune.study import create_study
    from mazeplan.tune.study_summary import StudySummary

    _check_positive("--budget", args.budget)
    _check_positive("--workers", args.workers)
    _check_positive("--batch", args.batch)
    if args.address and args.engine != "ray":
        raise MazeplanError("--address needs --engine ray")
    if args.address:
        from mazeplan.tune.engines import check_ray_address

        check_ray_address(args.address)  # before the work: Ray itself retries for minutes
    if args.storage:
        from mazeplan.tune.store.storage import storage_path

        args.store = storage_path(args.storage)
    if args.store and not Path(args.store).resolve().parent.is_dir():
        raise MazeplanError(f"--store {args.store}: the folder does not exist")
    space = default_space()
    model = TunerModel.load(args.model) if args.model else None
    if model is not None and args.strategy != "ordinal":
        raise MazeplanError("--model is only used by --strategy ordinal")
    scenario_data = _load_scenario_data(args.scenario)
    mazes = [load_endpoints(m, args) for m in args.mazes]
    for path, maze in zip(args.mazes, mazes):  # every maze before the work on the first
        try:
            space.check_legend(maze.legend)
        except MazeplanError as err:
            raise MazeplanError(f"{path}: {err}") from None
    scenarios = [_scenario(m, scenario_data, args.scenario, args.planner) for m in mazes]
    budget = args.budget if args.budget is not None else (None if args.strategy == "grid" else 50)
    if budget is not None and space.discrete and budget > space.size:
        print(f"mazeplan: note: --budget {budget} is more than the {space.size} points of the design space; each "
              f"study stops after at most {space.size} evaluations", file=sys.stderr)
    # a study is keyed on the model's content, not its file name (a model retrained in place is another run)
    model_id = (model or default_model()).digest() if args.strategy == "ordinal" else ""
    engine = make_engine(args.engine, args.workers, args.address)
    try:
        for path, sc in zip(args.mazes, scenarios):
            strategy = make_strategy(args.strategy, **({"model": model} if args.strategy == "ordinal" else {}))
            study = create_study(sc, space, strategy, seed=args.seed, store=args.store, engine=engine, batch=args.batch,
                          strategy_id=model_id)
            t0 = time.perf_counter()
            try:
                result = study.run(budget, progress=not (args.no_progress or args.json) and sys.stderr.isatty())
                summary = StudySummary.of(study, result, time.perf_counter() - t0, maze=path, strategy=args.strategy,
                                          seed=args.seed, batch=args.batch, planner=args.planner, engine=args.engine,
                                          store=args.store)
            finally:
                study.close()
            print(summary.to_json() if args.json else "\n".join(summary.lines()))
    finally:
        engine.close()
    return 0


def tune_train(args: argparse.Namespace) -> int:
    """Evaluate random points on each maze (:func:`~mazeplan.tune.training.training_data`), fit the ranking model,
    save it."""
    from mazeplan.formats import load_maze
    from mazeplan.tune.engines import LocalEngine
    from mazeplan.tune.ordinal.model import train_model
    from mazeplan.tune.space import default_space
    from mazeplan.tune.training import training_data

    _check_positive("--points", args.points)
    _check_positive("--workers", args.workers)
    if len(args.mazes) < 2:
        raise MazeplanError("tune-train needs at least 2 training mazes (C is chosen by cross-validation across them)")
    from tqdm import tqdm

    from mazeplan.files import check_output
    from mazeplan.tune.ordinal.model import is_model_file

    out = check_output(args.output, "-o", "a tuner model", is_model_file, inputs=[*args.mazes, args.scenario],
                       force=args.force, suffixes=(".json",))  # before the training work, not after
    space = default_space()
    scenario_data = _load_scenario_data(args.scenario)
    mazes = [load_maze(path) for path in args.mazes]
    scenarios = [_scenario(maze, scenario_data, args.scenario) for maze in mazes]
    for maze in mazes:
        space.check_legend(maze.legend)
    t0 = time.perf_counter()
    with LocalEngine(args.workers) as engine, tqdm(total=min(args.points, space.size) * len(mazes), unit="eval",
                                                   desc="tune-train",
                                                   disable=args.no_progress or not sys.stderr.isatty()) as bar:
        data = training_data(scenarios, space, args.points, args.seed, engine, progress=bar.update)
    eval_seconds = time.perf_counter() - t0
    model = train_model(data, space, seed=args.seed)
    model.info["training_evaluations"] = sum(len(d.points) for d in data)
    model.info["training_evaluation_seconds"] = round(eval_seconds, 2)
    model.save(out)
    print(f"wrote {out}: {len(data)} mazes, {model.info['training_evaluations']} evaluations in {eval_seconds:.1f} s, "
          f"fit {model.info['fit_seconds']} s, C = {model.C:g}, cross-validated Kendall tau "
          f"{max(model.info['cv_kendall_tau'].values()):.3f}")
    return 0
