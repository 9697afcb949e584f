"""Choosing the ordinal strategy's transfer settings for the drawn suites on training data alone.

The model is trained on the drawn training suite (RULES.md, second rule: 36 braided and
multi-modal mazes at 40, 48 and 64, screening samples); it is then run on the exhaustive tables
of the *first* rule's 16 training mazes (braided 48 x 48, other seeds and sites: training mazes
of the earlier benchmark, never a test or out-of-distribution maze of either rule), with each set
of options given, against random search, q = 8, eps = 1 %. Prints per maze the median
evaluations, and the geometric mean and the worst maze of the speedup over random:

    .venv/bin/python benchmarks/tuner/dev_drawn.py --seeds 10 --variant full= no_portfolio=portfolio=false
"""

from __future__ import annotations

import argparse
import json
import math
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from mazeplan.bench.tuner.benchmark import training_data
from mazeplan.bench.tuner.first_rule import chosen
from mazeplan.bench.tuner.runs import run_one
from mazeplan.bench.tuner.truth import OutcomeTable, table_path
from mazeplan.tune.ordinal.model import TunerModel, train_model
from mazeplan.tune.ordinal.search import OrdinalSearch
from mazeplan.tune.space import default_space
from mazeplan.tune.strategies import register

V1 = Path("benchmarks/tuner")
V2 = Path("benchmarks/tuner/v2")


def _maze(job):  # type: ignore[no-untyped-def]
    model_dict, maze, site, seeds, variants = job
    from threadpoolctl import threadpool_limits

    space = default_space()
    model = TunerModel.from_dict(model_dict)
    for name, options in variants.items():
        register(name, lambda options=options: OrdinalSearch(model=model, **options))
    table = OutcomeTable.load(table_path(V1, "training", maze, "full"))
    sc = site.scenario(maze)
    with threadpool_limits(1):
        return maze.name, {s: [run_one(sc, table, space, s, seed, None, space.size)["evals"]["0.01"]
                               for seed in range(seeds)] for s in (*variants, "random")}


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--seeds", type=int, default=10)
    p.add_argument("--variant", nargs="+", default=["full="],
                   help="NAME=opt:json,opt:json (OrdinalSearch options; empty for the defaults)")
    p.add_argument("--out", help="also write the medians as JSON there")
    args = p.parse_args()
    variants = {}
    for v in args.variant:
        name, _, opts = v.partition("=")
        variants[name] = {k: json.loads(x) for k, x in (o.split(":", 1) for o in opts.split(",") if o)}
    space = default_space()
    model = train_model(training_data(V2, space), space)
    mazes = chosen(V1, "training")
    jobs = [(model.to_dict(), m, s, args.seeds, variants) for m, s in mazes]
    with ProcessPoolExecutor(2) as pool:
        results = dict(pool.map(_maze, jobs))
    medians = {n: {s: float(np.median([space.size if e is None else e for e in r[s]]))
                   for s in r} for n, r in results.items()}
    for n, row in medians.items():
        print(n, " ".join(f"{s} {v:g}" for s, v in row.items()))
    for name in variants:
        ratios = [row["random"] / row[name] for row in medians.values()]
        print(f"{name} {variants[name]}: geometric mean {math.exp(np.mean(np.log(ratios))):.2f}x over random, "
              f"worst {min(ratios):.2f}x, below 0.8x: {sum(r < 0.8 for r in ratios)} of {len(ratios)}")
    if args.out:
        Path(args.out).write_text(json.dumps({"variants": variants, "medians": medians}, indent=1))


if __name__ == "__main__":
    main()
