"""``mazeplan generate`` and ``mazeplan show``."""

from __future__ import annotations

import argparse

from mazeplan.cli.map_options import add_footprint_options, add_map_options, inflate_for, load_for_solve
from mazeplan.cli.options import (
    MAZE_HELP,
    ROS_SUFFIXES,
    add_model_options,
    add_problem_options,
    dynamics_from,
    rewards_from,
    whole,
)
from mazeplan.cli.parser import defer

KIND_OPTIONS = ("lanes", "lane_width", "corridor_width", "room_size", "wall_fraction", "bump_fraction", "oil_fraction")


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add ``generate`` and ``show``."""
    g = sub.add_parser("generate", help="generate a seeded maze")
    defer(g, _generate_options)
    g.set_defaults(handler=generate)

    s = sub.add_parser("show", help="print a maze, optionally with its planned path")
    s.add_argument("maze", help=MAZE_HELP)
    s.add_argument("--path", action="store_true", help="solve and draw the path as '*'")
    add_problem_options(s)
    add_model_options(s)
    add_map_options(s, path_out=False)
    add_footprint_options(s)
    s.set_defaults(handler=show)


def _generate_options(g: argparse.ArgumentParser) -> None:
    import inspect

    from mazeplan.generate import GENERATORS

    g.add_argument("kind", choices=sorted(GENERATORS))
    defaults = {k: {n: p.default for n, p in inspect.signature(f).parameters.items()} for k, f in GENERATORS.items()}

    def shown(option: str) -> str:
        return ", ".join(f"{k} {d[option]}" for k, d in sorted(defaults.items()) if option in d)

    g.add_argument("--rows", type=whole(None), help=f"grid rows (default: {shown('rows')}; each kind states its "
                   "smallest)")
    g.add_argument("--cols", type=whole(None), help=f"grid columns (default: {shown('cols')})")
    g.add_argument("--seed", type=whole(0), default=0, help="seed of the layout (default 0)")
    for name in KIND_OPTIONS:
        g.add_argument("--" + name.replace("_", "-"), type=float if "fraction" in name else whole(1),
                       help=f"{name.replace('_', ' ')} (default: {shown(name)})")
    g.add_argument("-o", "--output", required=True, help="file to write; its suffix picks the format: .txt (or "
                   "any other) mazeplan text, .json, .map Moving AI (no start or goal kept), .yaml a ROS map; - "
                   "writes mazeplan text to standard output")
    g.add_argument("--force", action="store_true", help="overwrite an existing file that is not a maze (or, "
                   "beside a .yaml, not an image)")


def generate(args: argparse.Namespace) -> int:
    """Write a generated maze."""
    import inspect
    from pathlib import Path

    from mazeplan.errors import MazeplanError
    from mazeplan.files import check_output
    from mazeplan.formats import format_text, is_maze_file, save_maze
    from mazeplan.formats.ros import SUFFIXES
    from mazeplan.formats.ros.maps import is_map_image, written_beside
    from mazeplan.generate import GENERATORS

    make = GENERATORS[args.kind]
    accepted = inspect.signature(make).parameters
    kwargs = {k: getattr(args, k) for k in ("rows", "cols", "seed", *KIND_OPTIONS) if getattr(args, k) is not None}
    unknown = [k for k in kwargs if k not in accepted]
    if unknown:
        raise MazeplanError(f"{args.kind} does not take --{unknown[0].replace('_', '-')}")
    if args.output == "-":
        print(format_text(make(**kwargs)), end="")
        return 0
    beside = written_beside(Path(args.output)) if Path(args.output).suffix in SUFFIXES else ()
    out = check_output(args.output, "-o", "a maze", is_maze_file, siblings=beside,
                       sibling_kind=("a PGM or PNG image", is_map_image), force=args.force)
    maze = make(**kwargs)
    save_maze(maze, out)
    note = f"; a .map keeps no start or goal: solve it with --start {_rc(maze.start)} --goal {_rc(maze.goal)}" \
        if out.suffix == ".map" else ""
    print(f"wrote {out} ({maze.shape[0]} x {maze.shape[1]}, start {maze.start}, goal {maze.goal}{note})")
    return 0


def _rc(cell: tuple[int, int]) -> str:
    return f"{cell[0]},{cell[1]}"


def show(args: argparse.Namespace) -> int:
    """Print a maze in the terminal (with ``--path``, its planned path; exit code 1 if it does not reach the goal)."""
    import sys

    import numpy as np

    from mazeplan.cli.options import check_gamma, check_model_options_need
    from mazeplan.formats import format_text
    from mazeplan.inflation import COST_PREFIX

    check_model_options_need(args, "--path", args.path)
    maze, frame = load_for_solve(args, planned=args.path)
    maze = inflate_for(args, maze, frame if str(args.maze).endswith(ROS_SUFFIXES) else None)
    result = None
    if args.path:
        from mazeplan.planning import plan

        result = plan(maze, rewards_from(args), dynamics_from(args), check_gamma(args.gamma))
    print(format_text(maze, result.path.cells if result else None, header=False), end="")
    names = maze.legend.names
    custom = [maze.legend.terrains[c] for c in sorted(set(np.unique(maze.terrain).tolist()))
              if names[c] not in ("free", "wall", "speed_bump", "oil")]
    costs = [t for t in custom if t.name.startswith(COST_PREFIX)]
    entries = [f"{t.symbol} {t.name}" for t in custom if t not in costs]
    if costs:  # the levels of an inflation cost, in one entry
        entries.append(f"{costs[0].symbol}..{costs[-1].symbol} inflation cost {costs[0].name[len(COST_PREFIX):]}"
                       f"..{costs[-1].name[len(COST_PREFIX):]} ({len(costs)} levels)")
    if entries:
        print("legend: " + ", ".join(entries))
    if result is not None and not result.path.reached:
        from mazeplan.plan_summary import stopped

        print(f"mazeplan: {stopped(result, 'the path drawn')}; exit code 1", file=sys.stderr)
        return 1
    return 0


__all__ = ["register"]
