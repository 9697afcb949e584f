"""The ``tuner`` suite of ``mazeplan bench`` (the same run as ``mazeplan bench-tuner``)."""

from __future__ import annotations

import argparse


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The suite's options."""
    from mazeplan.cli.tune_command import add_bench_arguments

    add_bench_arguments(parser)


def run(args: argparse.Namespace) -> int:
    """Run the tuner benchmark; the exit code."""
    from mazeplan.cli.tune_command import bench_tuner

    return bench_tuner(args)
