"""Sweep counts with walled-off pockets settled apart (issue 19, item 1): seed 0's multi-modal maze.

Usage::

    PYTHONPATH=src .venv/bin/python benchmarks/pockets.py --label after --out /tmp/after.json
    PYTHONPATH=OTHER/src .venv/bin/python benchmarks/pockets.py --label before --out /tmp/before.json
    .venv/bin/python benchmarks/pockets.py --table /tmp/before.json /tmp/after.json

The cases are the paper report's: the convergence study (40 x 40, high-penalty rewards, slip 0.2 on oil,
theta 1e-8, every gamma of the full run) for the paper's policy iteration and index-order value iteration, with
the largest value gap to exact policy iteration; and the scaling runs (deterministic, gamma 0.99, theta 0.01, sides
40, 80, 160); ``--quick``: the quick report's (20 x 20, its gammas; sides 20, 40, 80). Counts only, no timing.
``--table`` writes ``benchmarks/results/pockets.{json,md}`` (``pockets_quick.{json,md}`` for quick runs).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import numpy as np

SOLVERS = ("PI (paper: iterative evaluation)", "VI (index order)")
RESULTS = Path(__file__).parent / "results"


def measure(label: str, quick: bool = False) -> dict[str, Any]:
    """The counts of the current ``mazeplan``."""
    import mazeplan
    from mazeplan.dynamics import Dynamics
    from mazeplan.experiments.config import PaperConfig
    from mazeplan.experiments.convergence import EXACT, OIL_SLIP
    from mazeplan.experiments.convergence import SOLVERS as STUDY
    from mazeplan.experiments.paper_mazes import PAPER_GAMMA, PAPER_SOLVER
    from mazeplan.generate import multi_modal
    from mazeplan.mdp.grid import GridMDP
    from mazeplan.rewards import RewardPolicy

    config = PaperConfig.quick() if quick else PaperConfig()
    rows, cols = config.complex_shape
    maze = multi_modal(rows=rows, cols=cols, seed=config.seed)
    out: dict[str, Any] = {"label": label, "config": "quick" if quick else "full", "source": mazeplan.__file__,
                           "convergence": [], "scaling": []}
    for gamma in config.gammas:
        mdp = GridMDP(maze, RewardPolicy.high_penalty(), Dynamics(slip={"oil": OIL_SLIP}), gamma)
        exact = STUDY[EXACT].solve(mdp).values
        for name in SOLVERS:
            sol = STUDY[name].solve(mdp)
            out["convergence"].append({"gamma": gamma, "solver": name, "iterations": sol.iterations,
                                       "sweeps": sol.sweeps, "gap": float(np.max(np.abs(sol.values - exact)))})
    for f in (1, 2, 4):
        mdp = GridMDP(multi_modal(rows=rows * f, cols=cols * f, seed=config.seed), RewardPolicy.high_penalty(),
                      Dynamics.deterministic(), PAPER_GAMMA)
        sol = PAPER_SOLVER.solve(mdp)
        out["scaling"].append({"side": rows * f, "states": mdp.n_states, "iterations": sol.iterations,
                               "sweeps": sol.sweeps})
    return out


def table(before: dict[str, Any], after: dict[str, Any]) -> str:
    """Markdown: before and after side by side."""
    b, a = before["label"], after["label"]
    lines = [f"Sweeps (and iterations) on seed 0's multi-modal maze ({after['config']} report), "
             f"`benchmarks/pockets.py` (`{b}` against `{a}`); gap: largest |V - V of exact PI|.", "",
             f"| gamma | solver | sweeps {b} | sweeps {a} | iterations {b} | iterations {a} | gap {b} | gap {a} |",
             "|---:|---|---:|---:|---:|---:|---:|---:|"]
    for x, y in zip(before["convergence"], after["convergence"], strict=True):
        lines.append(f"| {x['gamma']} | {x['solver']} | {x['sweeps']} | {y['sweeps']} | {x['iterations']} | "
                     f"{y['iterations']} | {x['gap']:.1e} | {y['gap']:.1e} |")
    lines += ["", "Scaling runs of the paper's PI (deterministic, gamma 0.99, theta 0.01):", "",
              f"| side | states | sweeps {b} | sweeps {a} | iterations {b} | iterations {a} |",
              "|---:|---:|---:|---:|---:|---:|"]
    for x, y in zip(before["scaling"], after["scaling"], strict=True):
        lines.append(f"| {x['side']} | {x['states']} | {x['sweeps']} | {y['sweeps']} | {x['iterations']} | "
                     f"{y['iterations']} |")
    return "\n".join(lines) + "\n"


def main() -> None:
    """Measure, or write the table of two measurements."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--label", default="this checkout")
    parser.add_argument("--out", type=Path)
    parser.add_argument("--quick", action="store_true", help="the quick report's sizes (20 x 20) and gammas")
    parser.add_argument("--table", nargs=2, type=Path, metavar=("BEFORE", "AFTER"))
    args = parser.parse_args()
    if args.table:
        before, after = (json.loads(p.read_text()) for p in args.table)
        stem = "pockets_quick" if after["config"] == "quick" else "pockets"
        RESULTS.mkdir(exist_ok=True)
        (RESULTS / f"{stem}.json").write_text(json.dumps({"before": before, "after": after}, indent=1) + "\n")
        (RESULTS / f"{stem}.md").write_text(table(before, after))
        return
    result = measure(args.label, args.quick)
    text = json.dumps(result, indent=1)
    if args.out:
        args.out.write_text(text + "\n")
    else:
        print(text)


if __name__ == "__main__":
    main()
