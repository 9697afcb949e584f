"""What the total-reward checks cost on ordinary mazes (issue 20, items 1 and 3b): solve and plan times.

Usage (one process per source tree, alternating, so both see the same machine)::

    flock /tmp/mazeplan-bench.lock .venv/bin/python benchmarks/total_reward.py --before OTHER/src --runs 5

The rule, fixed before any run: seed 0's multi-modal maze (the generator's defaults but the size) at 256 x 256,
the default rewards and dynamics (slip 0.2 on oil), solved by ``PolicyIteration.fast()`` at gamma 1 and 0.99
(``solve``), and ``plan()`` at gamma 1 (solve plus the traced path); ``solve_batch`` of 16 reward
policies (penalties -1 .. -16 on speed bumps) at gamma 1 on the 128 x 128 maze. Each timing is the median of
``--runs`` fresh processes' second call (the first call compiles and warms caches); the interval is min-max.
Writes ``benchmarks/results/total_reward.{json,md}``.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

RESULTS = Path(__file__).parent / "results"
CASES = [("solve", 256, 1.0), ("solve", 256, 0.99), ("plan", 256, 1.0), ("batch", 128, 1.0)]


def measure(kind: str, side: int, gamma: float) -> float:
    """Seconds of the second call of one case in this process."""
    from mazeplan import GridMDP, PolicyIteration, RewardPolicy
    from mazeplan.generate import multi_modal
    from mazeplan.planning import plan
    from mazeplan.solve import solve_batch

    maze = multi_modal(side, side, seed=0)
    designs = [RewardPolicy(penalty={"speed_bump": -float(k)}) for k in range(1, 17)]

    def once() -> float:
        t0 = time.perf_counter()
        if kind == "plan":
            plan(maze, gamma=gamma)
        elif kind == "batch":
            solve_batch(GridMDP(maze, gamma=gamma), designs, gamma, solver=PolicyIteration.fast())
        else:
            PolicyIteration.fast().solve(GridMDP(maze, gamma=gamma))
        return time.perf_counter() - t0

    once()
    return once()


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--before", required=True, help="src folder of the peer (e.g. main's)")
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--case", nargs=3, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.case:
        print(measure(args.case[0], int(args.case[1]), float(args.case[2])))
        return
    trees = {"before": str(Path(args.before).resolve()), "after": str(Path(__file__).resolve().parents[1] / "src")}
    times: dict[str, dict[str, list[float]]] = {}
    for kind, side, gamma in CASES:
        key = f"{kind} {side}x{side} gamma {gamma:g}"
        times[key] = {"before": [], "after": []}
        for _ in range(args.runs):
            for label, src in trees.items():
                env = {**os.environ, "PYTHONPATH": src}
                out = subprocess.run([sys.executable, __file__, "--before", src, "--case", kind, str(side), str(gamma)],
                                     env=env, capture_output=True, text=True, check=True)
                times[key][label].append(float(out.stdout.strip().splitlines()[-1]))
    write(times, args.runs)


def write(times: dict[str, dict[str, list[float]]], runs: int) -> None:
    import numpy as np

    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "total_reward.json").write_text(json.dumps(times, indent=1))
    lines = ["# Total-reward checks: cost on ordinary mazes (issue 20)", "",
             "Command: `flock /tmp/mazeplan-bench.lock .venv/bin/python benchmarks/total_reward.py "
             f"--before MAIN/src --runs {runs}` (MAIN: `git archive main src`); rule and cases in the script's "
             "docstring. Seconds, median of the fresh processes' second call [min-max]; ratio after / before.", "",
             "| case | before (main) | after (branch) | ratio |", "|---|---|---|---|"]
    for key, t in times.items():
        b, a = np.median(t["before"]), np.median(t["after"])
        lines.append(f"| {key} | {b:.4f} [{min(t['before']):.4f}-{max(t['before']):.4f}] | "
                     f"{a:.4f} [{min(t['after']):.4f}-{max(t['after']):.4f}] | {a / b:.2f} |")
    (RESULTS / "total_reward.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
