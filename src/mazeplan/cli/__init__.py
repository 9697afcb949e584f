"""The ``mazeplan`` command: one thin handler per subcommand over the public API.

Each subcommand lives in its own module with ``register(subparsers)``, which adds its parser
and sets ``handler`` (a function of the parsed arguments returning an exit code).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from mazeplan.cli import bench_command, maze_commands, paper_command, solve_command, tune_command
from mazeplan.errors import MazeplanError

COMMAND_MODULES = [maze_commands, solve_command, paper_command, tune_command, bench_command]


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand."""
    parser = argparse.ArgumentParser(prog="mazeplan", description="Plan paths on grid maps with dynamic programming "
                                     "and tune the planner's reward design.")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for module in COMMAND_MODULES:
        module.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command; errors in the input print one line and return exit code 2."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.handler(args))
    except MazeplanError as err:
        print(f"mazeplan: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("mazeplan: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
