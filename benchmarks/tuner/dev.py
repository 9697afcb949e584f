"""Tuning the ordinal strategy's settings on the training suite only (RULES.md allows it there alone).

Exhaustive ground truth of the training mazes (computed once, cached beside their screening
samples as ``training/<maze>.full.json.gz``); 4 folds: a model trained on the screening samples of
12 training mazes, the ordinal strategy (with the settings given) run on the exhaustive tables of
the 4 held out, against random search, q = 8 points per ask. Prints the median evaluations to
eps = 1 % per maze and the geometric-mean speedup over random. The test and out-of-distribution
suites are never read. How the shipped defaults were chosen:

    nice -n 10 .venv/bin/python benchmarks/tuner/dev.py --seeds 10 --set spread_batch=true explore=0.2

and the model's C = 100 (``--model cs=[100.0]``; ``--random-cache FILE`` keeps random search's runs
between calls, ``--train full`` trains on the exhaustive training tables instead).
"""

from __future__ import annotations

import argparse
import json
import math
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from mazeplan.bench.tuner.first_rule import chosen, training_data
from mazeplan.bench.tuner.runs import run_one
from mazeplan.bench.tuner.truth import OutcomeTable, build_table, table_path
from mazeplan.tune.ordinal.model import TunerModel, train_model
from mazeplan.tune.ordinal.search import OrdinalSearch
from mazeplan.tune.space import default_space
from mazeplan.tune.strategies import register

CACHE = Path("benchmarks/tuner")


def _fold(job):  # type: ignore[no-untyped-def]
    model_dict, held, seeds, options, strategies = job
    from threadpoolctl import threadpool_limits

    space = default_space()
    model = TunerModel.from_dict(model_dict)
    register("ordinal_dev", lambda fold=model: OrdinalSearch(model=fold, **options))  # this fold's model
    out = {}
    with threadpool_limits(1):
        for maze, site in held:
            table = OutcomeTable.load(table_path(CACHE, "training", maze, "full"))
            sc = site.scenario(maze)
            out[maze.name] = {s: [run_one(sc, table, space, s, seed, None, space.size)["evals"]["0.01"]
                                  for seed in range(seeds)] for s in ("ordinal_dev", "random")}
    return out


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--seeds", type=int, default=10)
    p.add_argument("--set", nargs="*", default=[], help="OrdinalSearch options, name=value (value as JSON)")
    p.add_argument("--model", nargs="*", default=[], help="train_model options, name=value (value as JSON)")
    p.add_argument("--train", choices=("screen", "full"), default="screen",
                   help="train each fold's model on the training mazes' screening samples or exhaustive tables")
    p.add_argument("--random-cache", help="JSON file keeping random search's results (they do not depend on --set)")
    args = p.parse_args()
    options = {k: json.loads(v) for k, v in (s.split("=", 1) for s in args.set)}
    model_opts = {k: json.loads(v) for k, v in (s.split("=", 1) for s in args.model)}
    space = default_space()
    mazes = chosen(CACHE, "training")
    with ProcessPoolExecutor(2) as pool:
        list(pool.map(build_table, [("training", m, s, "full", str(CACHE), space) for m, s in mazes]))
    data = training_data(CACHE, space, args.train)
    folds = [list(range(i, len(mazes), 4)) for i in range(4)]
    cached = json.loads(Path(args.random_cache).read_text()) if args.random_cache and Path(
        args.random_cache).exists() else {}
    strategies = ("ordinal_dev",) if len(cached) == len(mazes) else ("ordinal_dev", "random")
    jobs = []
    taus = []
    for held in folds:
        model = train_model([d for i, d in enumerate(data) if i not in held], space, **model_opts)
        taus.append(max(model.info["cv_kendall_tau"].values()))
        jobs.append((model.to_dict(), [mazes[i] for i in held], args.seeds, options, strategies))
    results = {}
    with ProcessPoolExecutor(2) as pool:
        for r in pool.map(_fold, jobs):
            results.update(r)
    for name, r in results.items():
        r.setdefault("random", cached.get(name))
    if args.random_cache and len(cached) < len(mazes):
        Path(args.random_cache).write_text(json.dumps({n: r["random"] for n, r in results.items()}))
    ratios = []
    for name, r in results.items():
        o, rnd = float(np.median(r["ordinal_dev"])), float(np.median(r["random"]))
        ratios.append(rnd / o)
        print(f"{name}: ordinal {o:g}, random {rnd:g}, speedup {rnd / o:.2f}")
    print(f"fold models' CV tau {[round(t, 3) for t in taus]}")
    print(f"geometric mean {math.exp(np.mean(np.log(ratios))):.2f}x, options {options}, model {model_opts}")


if __name__ == "__main__":
    main()
