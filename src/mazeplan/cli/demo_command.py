"""``mazeplan demo``: the main job on a built-in default, for ``make demo``."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from mazeplan.dynamics import Dynamics
from mazeplan.formats import save_maze
from mazeplan.rewards import RewardPolicy


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add ``demo``."""
    p = sub.add_parser("demo", help="generate the paper's two maze kinds, solve with both presets, draw them")
    p.add_argument("--out", default="out", help="output folder (default out/)")
    p.add_argument("--seed", type=int, default=0)
    p.set_defaults(handler=demo)


def demo(args: argparse.Namespace) -> int:
    """Write mazes, heatmaps, path comparisons and a summary JSON to ``args.out``."""
    from mazeplan.generate import multi_lane, multi_modal
    from mazeplan.planning import plan
    from mazeplan.plot import plot_path, save_figure, save_plan_figure

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    mazes = {"simple": multi_lane(seed=args.seed), "complex": multi_modal(seed=args.seed)}
    summary = {}
    for label, maze in mazes.items():
        save_maze(maze, out / f"{label}_maze.txt")
        plans = {}
        for preset in ("low_penalty", "high_penalty"):
            result = plan(maze, RewardPolicy.preset(preset), Dynamics.deterministic(), gamma=0.99)
            plans[preset] = result
            figure = out / f"{label}_{preset}_values.png"
            save_plan_figure(result, figure)
            summary[f"{label}/{preset}"] = {
                "steps": result.path.steps, "terrain_hits": result.path.terrain_hits,
                "reward": result.accumulated_reward(), "iterations": result.solution.iterations,
                "seconds": round(result.solution.seconds, 4), "figure": str(figure),
            }
            print(f"{label:8s} {preset:13s} steps {result.path.steps:3d}  reward {result.accumulated_reward():8.2f}  "
                  f"hits {result.path.terrain_hits}  PI iterations {result.solution.iterations}")
        names = list(plans)
        save_figure(plot_path(maze, [plans[k].path for k in names], labels=[k.replace("_", " ") for k in names]),
                    out / f"{label}_paths.png")
    (out / "summary.json").write_text(json.dumps(summary, indent=1))
    print(f"wrote mazes, heatmaps, path comparisons and summary.json to {out}/")
    return 0
