"""``mazeplan solve``."""

from __future__ import annotations

import argparse
import contextlib
import math
from collections.abc import Iterator
from typing import Any

from mazeplan.cli.map_options import (
    add_footprint_options,
    add_map_options,
    footprint_line,
    inflate_for,
    load_for_solve,
    write_path_out,
)
from mazeplan.cli.options import (
    MAZE_HELP,
    ROS_SUFFIXES,
    add_model_options,
    add_problem_options,
    check_gamma,
    check_terrain_options,
    connectivity_of,
    dynamics_from,
    rewards_from,
)


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add ``solve``."""
    p = sub.add_parser("solve", help="solve a maze and trace the path")
    p.add_argument("maze", help=MAZE_HELP)
    add_solver_options(p)
    add_problem_options(p)
    add_model_options(p)
    add_output_options(p)
    add_map_options(p)
    add_footprint_options(p)
    p.set_defaults(handler=solve)


def add_solver_options(p: argparse.ArgumentParser) -> None:
    """Which solver, and its stopping rule."""
    g = p.add_argument_group("solver")
    g.add_argument("--algorithm", choices=("pi", "vi", "mpi"), default="pi",
                   help="policy iteration (default), value iteration, modified policy iteration")
    g.add_argument("--evaluation", choices=("iterative", "exact"), default="exact",
                   help="policy evaluation of pi: exact, block by block (default, the fastest), or the paper's "
                        "iterative sweeps (its Algorithms 1-3)")
    g.add_argument("--theta", type=float, default=DEFAULT_THETA, help="evaluation threshold of pi / tolerance of "
                   f"vi, mpi, below the smallest reward (default {DEFAULT_THETA:g})")


def add_output_options(p: argparse.ArgumentParser) -> None:
    """What the command writes besides the summary."""
    g = p.add_argument_group("output")
    g.add_argument("--plot", metavar="OUT", help="write the value heatmap with the path (.png or .svg)")
    g.add_argument("--json", action="store_true", help="print one JSON object")
    g.add_argument("--force", action="store_true", help="overwrite an existing --plot or --path-out file that is "
                   "not a figure or a path mazeplan wrote")
    g.add_argument("--changes", metavar="FILE",
                   help="replay terrain changes after the solve, one replan per batch (lines 'ROW,COL TERRAIN', "
                        "batches ended by '---'; '-' reads standard input), printing each replan's time and touched "
                        "states (a batch that cuts the goal off is reported as such, and the replay goes on); the "
                        "path, value and plot are the last maze's, the exit code 1 if its goal cannot be reached")


#: ``--theta``'s default.
DEFAULT_THETA = 1e-6


def check_theta(theta: float, rewards: Any, maze: Any) -> float:
    """``theta``, or a clear error if it is not below the smallest reward of the problem (a step, a wall bump, the
    goal, a terrain's penalty): a tolerance that large cannot tell one move from another.

    Example:
        >>> from mazeplan import RewardPolicy, parse_text
        >>> check_theta(100.0, RewardPolicy(), parse_text("S.G"))
        Traceback (most recent call last):
        ...
        mazeplan.errors.MazeplanError: --theta 100 cannot give the values' digits: it is not below the smallest \
reward of the problem, 1 (a step, a wall bump, the goal or a terrain's penalty); give a smaller one (default 1e-06)
    """
    counts = maze.counts()
    entry = [r for r, t in zip(rewards.entry_rewards(maze.legend), maze.legend.terrains) if counts[t.name]]
    sizes = [abs(r) for r in (rewards.step, rewards.goal, rewards.wall_bump, *entry) if r]
    if sizes and math.isfinite(theta) and theta >= min(sizes):
        from mazeplan.errors import MazeplanError
        from mazeplan.plan_summary import number

        raise MazeplanError(f"--theta {theta:g} cannot give the values' digits: it is not below the smallest reward "
                            f"of the problem, {number(min(sizes))} (a step, a wall bump, the goal or a terrain's "
                            f"penalty); give a smaller one (default {DEFAULT_THETA:g})")
    return theta


def solver_from(args: argparse.Namespace) -> Any:
    """The solver the options describe."""
    from mazeplan.solve import ModifiedPolicyIteration, PolicyIteration, ValueIteration

    if args.algorithm == "vi":
        return ValueIteration(theta=args.theta)
    if args.algorithm == "mpi":
        return ModifiedPolicyIteration(theta=args.theta)
    if args.evaluation == "exact":
        return PolicyIteration.fast(theta=args.theta)
    return PolicyIteration(evaluation="iterative", theta=args.theta)


def describe(args: argparse.Namespace) -> str:
    """The solver in words, for the summary.

    Example:
        >>> describe(argparse.Namespace(algorithm="pi", evaluation="exact", theta=1e-6))
        'policy iteration, exact evaluation, theta 1e-06'
    """
    if args.algorithm == "pi":
        return f"policy iteration, {args.evaluation} evaluation, theta {args.theta:g}"
    return f"{'value' if args.algorithm == 'vi' else 'modified policy'} iteration, tolerance {args.theta:g}"


def solve(args: argparse.Namespace) -> int:
    """Solve, print the summary (:class:`~mazeplan.plan_summary.PlanSummary`) or its JSON, draw the plot; exit code 1
    unless the intended moves reach the goal or the policy arrives surely (slips carrying it, the path shown is then
    its most likely trajectory)."""
    from mazeplan.errors import MazeplanError
    from mazeplan.formats.changes import load_changes
    from mazeplan.plan_summary import summarize
    from mazeplan.planning import plan

    check_gamma(args.gamma)
    check_outputs(args)
    if args.changes == "-" and args.maze == "-":
        raise MazeplanError("the maze and --changes cannot both be read from standard input ('-')")
    maze, frame = load_for_solve(args)
    ros = str(args.maze).endswith(ROS_SUFFIXES)
    maze = inflate_for(args, maze, frame if ros else None)
    batches = load_changes(args.changes, maze) if args.changes else []
    check_terrain_options(args, maze)
    if args.theta != DEFAULT_THETA:  # a tolerance the user chose; the default must not refuse tiny rewards
        check_theta(args.theta, rewards_from(args), maze)
    connectivity, why = connectivity_of(args)
    with elapsed(f"solving {maze.shape[0]} x {maze.shape[1]}", enabled=not args.json):
        result = plan(maze, rewards_from(args), dynamics_from(args), args.gamma, solver_from(args))
    footprint = ({"robot_radius": args.robot_radius, "inflation_radius": args.inflation_radius,
                  "cost_scaling": args.cost_scaling, "cost_weight": args.cost_weight}
                 if args.robot_radius is not None else None)
    summary = summarize(result, batches, source=args.maze, gamma=args.gamma, theta=args.theta,
                        algorithm=args.algorithm, evaluation=args.evaluation if args.algorithm == "pi" else None,
                        solver_words=describe(args), connectivity=connectivity, connectivity_why=why,
                        footprint=footprint, footprint_line=footprint_line(args, maze, ros), changes=args.changes)
    if args.plot:
        from mazeplan.plot import save_plan_figure

        save_plan_figure(summary.plan, args.plot)
    write_path_out(args, summary.plan.path.cells, frame)
    if args.json:
        print(summary.to_json())
    else:
        print("\n".join(summary.lines()))
        for out in (args.plot, args.path_out):
            if out:
                print(f"wrote {out}")
    why_not = summary.failure()
    if why_not:
        import sys

        print(f"mazeplan: {why_not}; exit code 1", file=sys.stderr)
    return summary.exit_code


def check_outputs(args: argparse.Namespace) -> None:
    """``--plot`` and ``--path-out`` under the output rule (:func:`~mazeplan.files.check_output`), before any work."""
    from mazeplan.files import check_output
    from mazeplan.formats.ros import SUFFIXES
    from mazeplan.formats.ros.maps import images_of

    ros_images = images_of(args.maze) if str(args.maze).endswith(SUFFIXES) else []
    inputs = [args.maze, args.scen, args.terrain_layer, args.changes, *ros_images]
    if args.plot:
        from mazeplan.plot.output import FORMATS, is_figure

        check_output(args.plot, "--plot", "a figure", is_figure, inputs=inputs, force=args.force,
                     suffixes=tuple(FORMATS))
    if args.path_out:
        from mazeplan.formats.paths import check_path_file, is_path_file

        check_output(check_path_file(args.path_out), "--path-out", "a path", is_path_file, inputs=inputs,
                     force=args.force)


@contextlib.contextmanager
def elapsed(what: str, enabled: bool) -> Iterator[None]:
    """A line on a terminal's stderr with the seconds spent, shown once ``what`` takes over a second."""
    import sys
    import threading

    if not (enabled and sys.stderr.isatty()):  # nothing to show: not even tqdm's import (tens of ms)
        yield
        return
    from tqdm import tqdm

    with tqdm(desc=what, bar_format="{desc}: {elapsed}", delay=1.0, leave=False) as bar:
        done = threading.Event()

        def tick() -> None:
            while not done.wait(0.5):
                bar.refresh()

        ticker = threading.Thread(target=tick, daemon=True)
        ticker.start()
        try:
            yield
        finally:
            done.set()
            ticker.join()
