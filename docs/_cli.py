"""The ``mazeplan`` parser with every subcommand's options in place, for the generated CLI reference."""

from __future__ import annotations

import argparse

from mazeplan.cli import build_parser


def full_parser() -> argparse.ArgumentParser:
    """``build_parser()``, with the options subcommands add on first use added now (formatting help adds them)."""
    parser = build_parser()
    todo = [parser]
    while todo:
        p = todo.pop()
        p.format_help()
        for action in p._actions:
            if isinstance(action, argparse._SubParsersAction):
                todo.extend(action.choices.values())
    return parser
