"""``mazeplan generate`` and ``mazeplan show``."""

from __future__ import annotations

import argparse

from mazeplan.cli.options import add_model_options, add_problem_options, dynamics_from, load_problem, rewards_from
from mazeplan.cli.parser import defer

KIND_OPTIONS = ("lanes", "lane_width", "corridor_width", "room_size", "wall_fraction", "bump_fraction", "oil_fraction")


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add ``generate`` and ``show``."""
    g = sub.add_parser("generate", help="generate a seeded maze")
    defer(g, _generate_options)
    g.set_defaults(handler=generate)

    s = sub.add_parser("show", help="print a maze, optionally with its planned path")
    s.add_argument("maze")
    s.add_argument("--path", action="store_true", help="solve and draw the path as '*'")
    add_problem_options(s)
    add_model_options(s)
    s.set_defaults(handler=show)


def _generate_options(g: argparse.ArgumentParser) -> None:
    from mazeplan.generate import GENERATORS

    g.add_argument("kind", choices=sorted(GENERATORS))
    g.add_argument("--rows", type=int)
    g.add_argument("--cols", type=int)
    g.add_argument("--seed", type=int, default=0)
    for name in KIND_OPTIONS:
        g.add_argument("--" + name.replace("_", "-"), type=float if "fraction" in name else int,
                       help=f"{name.replace('_', ' ')} (kinds that take it)")
    g.add_argument("-o", "--output", required=True, help="file to write (.txt or .json)")


def generate(args: argparse.Namespace) -> int:
    """Write a generated maze."""
    import inspect

    from mazeplan.errors import MazeplanError
    from mazeplan.formats import save_maze
    from mazeplan.generate import GENERATORS

    make = GENERATORS[args.kind]
    accepted = inspect.signature(make).parameters
    kwargs = {k: getattr(args, k) for k in ("rows", "cols", "seed", *KIND_OPTIONS) if getattr(args, k) is not None}
    unknown = [k for k in kwargs if k not in accepted]
    if unknown:
        raise MazeplanError(f"{args.kind} does not take --{unknown[0].replace('_', '-')}")
    maze = make(**kwargs)
    save_maze(maze, args.output)
    print(f"wrote {args.output} ({maze.shape[0]} x {maze.shape[1]}, start {maze.start}, goal {maze.goal})")
    return 0


def show(args: argparse.Namespace) -> int:
    """Print a maze in the terminal."""
    from mazeplan.formats import format_text

    maze = load_problem(args)
    path = None
    if args.path:
        from mazeplan.planning import plan

        path = plan(maze, rewards_from(args), dynamics_from(args), args.gamma).path.cells
    print(format_text(maze, path), end="")
    return 0


__all__ = ["register"]
