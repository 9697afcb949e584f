"""``mazeplan solve``."""

from __future__ import annotations

import argparse
import contextlib
import json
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


def number(x: float) -> str:
    """A count or a reward as people write it: whole numbers in full, others to 6 significant digits.

    Example:
        >>> number(10_000_000.0), number(-7.41421356), number(float("-inf"))
        ('10000000', '-7.41421', '-inf')
    """
    if math.isfinite(x) and float(x).is_integer() and abs(x) < 1e16:
        return f"{int(x)}"
    return f"{x:.6g}" if not math.isfinite(x) or abs(x) < 1e6 else f"{x:.1f}"


def terrain_entered(hits: dict[str, int]) -> str:
    """The terrain a path enters, in words, an inflation cost's levels summed in one entry.

    Example:
        >>> terrain_entered({"oil": 1, "inflation_40": 2, "inflation_10": 1})
        'oil 1, inflation cost 3 (cost 10..40)'
    """
    from mazeplan.inflation import COST_PREFIX

    levels = sorted(int(k[len(COST_PREFIX):]) for k in hits if k.startswith(COST_PREFIX))
    words = [f"{k} {v}" for k, v in hits.items() if not k.startswith(COST_PREFIX)]
    if levels:
        cells = sum(hits[f"{COST_PREFIX}{c}"] for c in levels)
        words.append(f"inflation cost {cells} (cost {levels[0]}..{levels[-1]})")
    return ", ".join(words) or "none"


#: Why a greedy path stops short of the goal, in words.
STOPS = {"loop": "it comes back to a cell it visited (a loop)", "dead_end": "it runs into a wall (a dead end)",
         "max_steps": "it ran past the step limit"}


def stopped(result: Any, what: str) -> str:
    """Why ``what`` (a path of ``result``, a :class:`~mazeplan.planning.Plan`) stops short of the goal, in words;
    when the start's value is 0, that the rewards give no reason to go (staying earns as much).

    Example:
        >>> from mazeplan import Dynamics, RewardPolicy, parse_text, plan
        >>> zero = RewardPolicy(step=0, goal=0, wall_bump=0)
        >>> lazy = plan(parse_text("S.G"), zero, Dynamics.deterministic(), gamma=1.0)
        >>> stopped(lazy, "the path")  # doctest: +ELLIPSIS
        'the path does not reach the goal: the rewards give no reason to move (the best the start can earn, 0, ...'
    """
    path = result.path
    where = f"after {path.steps} steps at {path.cells[-1]} {STOPS.get(path.reason, path.reason)}"
    if result.value_at_start == 0:
        return (f"{what} does not reach the goal: the rewards give no reason to move (the best the start can earn, 0, "
                f"is earned without arriving; give a negative --reward-step or a positive --reward-goal); {where}")
    return f"{what} does not reach the goal: {where}"


def solve(args: argparse.Namespace) -> int:
    """Solve, print the summary or JSON, draw the plot; exit code 1 unless the intended moves reach the goal or
    the policy arrives surely (slips carrying it, the path shown is then its most likely trajectory)."""
    import numpy as np

    from mazeplan.errors import MazeplanError
    from mazeplan.formats.changes import load_changes
    from mazeplan.planning import plan
    from mazeplan.rollout import greedy_path
    from mazeplan.solve import PolicyIteration
    from mazeplan.solve.hidden import hidden_goal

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
    solved = result.solution  # the first solve's figures; the replans report their own
    result, replans = replay(result, batches)
    sol, path, arrives = result.solution, result.path, result.arrival
    likely = path.reached and not greedy_path(result.mdp, sol.policy).reached  # slips carry it, intended moves do not
    report = {
        "maze": args.maze,
        "algorithm": args.algorithm,
        "evaluation": args.evaluation if args.algorithm == "pi" else None,
        "gamma": args.gamma,
        "connectivity": connectivity,
        **({"robot_radius": args.robot_radius, "inflation_radius": args.inflation_radius,
            "cost_scaling": args.cost_scaling, "cost_weight": args.cost_weight}
           if args.robot_radius is not None else {}),
        "converged": bool(solved.converged),
        "iterations": solved.iterations,
        "sweeps": solved.sweeps,
        "seconds": round(solved.seconds, 6),
        **({"changes": args.changes, "replans": replans} if args.changes else {}),
        "start": list(maze.start),
        "goal": list(maze.goal),
        "value_at_start": result.value_at_start if math.isfinite(result.value_at_start) else None,
        "reached_goal": path.reached,
        "success_probability": arrives.success_probability,
        "expected_steps": arrives.expected_steps if math.isfinite(arrives.expected_steps) else None,
        "path_kind": "most_likely" if likely else "intended",
        "path": [list(c) for c in path.cells],
        "path_steps": path.steps,
        "path_length": path.length,
        "terrain_hits": path.terrain_hits,
        "accumulated_reward": result.accumulated_reward(),
        "discounted_reward": result.accumulated_reward(discounted=True),
    }
    # the diagnosis from values to the default tolerance: a loose one's values may blame the wrong cause
    exact = sol if args.theta <= DEFAULT_THETA else PolicyIteration.fast().solve(result.mdp)
    hidden = hidden_goal(result.mdp, exact)
    report["hidden_goal"] = {"cells": hidden.count, "cause": hidden.cause, "suggested_gamma": hidden.suggested_gamma,
                             "reward_loop": hidden.reward_loop,
                             **({"min_moves": int(hidden.steps.min()), "median_moves": float(np.median(hidden.steps)),
                                 "max_moves": int(hidden.steps.max())} if hidden.count else {})}
    if args.plot:
        from mazeplan.plot import save_plan_figure

        save_plan_figure(result, args.plot)
    write_path_out(args, path.cells, frame)
    if args.json:
        print(json.dumps(report))
    else:
        hits = terrain_entered(path.terrain_hits)
        print(f"{maze.name}: {maze.shape[0]} x {maze.shape[1]}, start {maze.start}, goal {maze.goal}, "
              f"{connectivity}-connected ({why})")
        footprint = footprint_line(args, maze, ros)
        if footprint:
            print(footprint)
        print(f"{describe(args)}, gamma {args.gamma:g}: {'converged' if solved.converged else 'NOT converged'} "
              f"after {solved.iterations} iterations, {solved.sweeps} sweeps, {solved.seconds:.3f} s")
        for k, r in enumerate(replans, start=1):
            outcome = (f"value at start {number(r['value_at_start'])}, path {r['path_steps']} steps" if r["reached"]
                       else "the goal is cut off from the start")
            print(f"replan {k}: {r['changed']} cells changed, {r['touched']} states touched ({r['solved']} re-solved "
                  f"in {r['regions']} regions), {1000 * r['seconds']:.2f} ms; {outcome}")
        print(f"value at start {number(result.value_at_start)}")
        kind = " (the most likely trajectory: the intended moves alone do not reach the goal)" if likely else ""
        print(f"path{kind}: {'reached the goal' if path.reached else 'did not reach the goal (' + path.reason + ')'}"
              f", {path.steps} steps, length {number(path.length)}, terrain entered: {hits}")
        print(f"the policy arrives with probability {arrives.success_probability:.6g}"
              + (f", in {number(arrives.expected_steps)} moves on average" if arrives.sure else ""))
        print(f"accumulated reward {number(report['accumulated_reward'])} "
              f"(discounted {number(report['discounted_reward'])})")
        if hidden.count:
            print(hidden.summary(result.mdp.cell_of))
        for out in (args.plot, args.path_out):
            if out:
                print(f"wrote {out}")
    if not (path.reached and (arrives.sure or not likely)):
        import sys

        if path.reached:
            print(f"mazeplan: the policy reaches the goal only with probability {arrives.success_probability:.6g} "
                  "and its intended moves do not; exit code 1", file=sys.stderr)
        elif replans and not replans[-1]["reached"]:
            source = "standard input" if args.changes == "-" else args.changes
            print(f"mazeplan: after the last batch of {source} the goal {maze.goal} cannot be reached from the "
                  f"start {maze.start}; exit code 1", file=sys.stderr)
        else:
            print(f"mazeplan: {stopped(result, 'the greedy path from the start')}; exit code 1", file=sys.stderr)
        return 1
    return 0


def replay(result: Any, batches: list[dict[tuple[int, int], str]]) -> tuple[Any, list[dict[str, Any]]]:
    """``result`` (a :class:`~mazeplan.planning.Plan`) after each batch of changes in turn, and what each replan
    did: a batch that cuts the goal off from the start is reported as such (``reached`` false, no value or path)
    and the replay goes on (a later batch may reopen it); the plan returned is the last maze's."""
    from mazeplan.replanning import followed, replanner_of

    replanner, start, replans = replanner_of(result), result.mdp.maze.start, []
    for changes in batches:
        done = replanner.replan(changes)
        reached = replanner.reaches_goal(start)
        row: dict[str, Any] = {"changed": done.changed, "touched": done.touched, "solved": done.solved,
                               "regions": done.regions, "seconds": round(done.seconds, 6), "reached": reached,
                               "value_at_start": None, "path_steps": None}
        if reached:
            result = followed(result, replanner)
            row.update(value_at_start=result.value_at_start, path_steps=result.path.steps)
        replans.append(row)
    return (followed(result, replanner) if batches and not replans[-1]["reached"] else result), replans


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
