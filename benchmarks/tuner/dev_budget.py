"""Choosing the ordinal strategy's search after the portfolio for small budgets, on training data alone.

Runs the shipped model on the exhaustive tables of the *first* rule's 16 training mazes (never a test or
out-of-distribution maze of either rule; the dev set of ``dev_drawn.py``) with each set of options given,
q = 8, and prints, per variant, the share of (maze, seed) runs within eps = 1 % of the best after 8, 16 and
32 evaluations, and the mazes never within 1 % at 16 (``--suite test`` / ``ood`` reports a choice on rule
v2's held-out suites):

    .venv/bin/python benchmarks/tuner/dev_budget.py --seeds 10 --variant now= trust8=trust:8
"""

from __future__ import annotations

import argparse
import json
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from mazeplan.bench.tuner.drawn import suite_tables
from mazeplan.bench.tuner.first_rule import chosen
from mazeplan.bench.tuner.runs import run_one
from mazeplan.bench.tuner.truth import OutcomeTable, table_path
from mazeplan.tune.ordinal.search import OrdinalSearch
from mazeplan.tune.space import default_space
from mazeplan.tune.strategies import register

V1 = Path("benchmarks/tuner")
BUDGETS = (8, 16, 32)


def _maze(job):  # type: ignore[no-untyped-def]
    maze, site, table, seeds, variants = job
    from threadpoolctl import threadpool_limits

    space = default_space()
    for name, options in variants.items():
        register(name, lambda options=options: OrdinalSearch(**options))
    table = table or OutcomeTable.load(table_path(V1, "training", maze, "full"))
    sc = site.scenario(maze)
    with threadpool_limits(1):
        return maze.name, {v: [run_one(sc, table, space, v, seed, None, max(BUDGETS))["evals"]["0.01"]
                               for seed in range(seeds)] for v in variants}


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--seeds", type=int, default=10)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--suite", choices=("dev", "test", "ood"), default="dev",
                   help="dev: the first rule's training mazes (for choosing); test, ood: rule v2's suites "
                        "(for reporting a choice already made, never for making it)")
    p.add_argument("--variant", nargs="+", default=["now="],
                   help="NAME=opt:json,opt:json (OrdinalSearch options; empty for the defaults)")
    args = p.parse_args()
    variants = {}
    for v in args.variant:
        name, _, opts = v.partition("=")
        variants[name] = {k: json.loads(x) for k, x in (o.split(":", 1) for o in opts.split(",") if o)}
    mazes = ([(m, s, None) for m, s in chosen(V1, "training")] if args.suite == "dev" else
             suite_tables(args.suite, Path("benchmarks/tuner/v2")))
    jobs = [(m, s, t, args.seeds, variants) for m, s, t in mazes]
    with ProcessPoolExecutor(args.workers) as pool:
        results = dict(pool.map(_maze, jobs))
    for name in variants:
        runs = {m: np.array([99 if e is None else e for e in r[name]]) for m, r in results.items()}
        shares = [np.mean([(e <= b).mean() for e in runs.values()]) for b in BUDGETS]
        missed = [m for m, e in runs.items() if not (e <= 16).any()]
        print(f"{name} {variants[name]}: within 1 % at " + ", ".join(f"{b}: {s:.0%}" for b, s in zip(BUDGETS, shares))
              + f"; never at 16: {len(missed)} of {len(runs)} {missed}")


if __name__ == "__main__":
    main()
