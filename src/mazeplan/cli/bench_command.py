"""``mazeplan bench SUITE``: benchmark suites, registered by name.

A suite is a module with ``add_arguments(parser)`` and ``run(args) -> exit code``. Add one by
one line in :data:`SUITES` (name -> module path and a line of help); it is imported only when run.
"""

from __future__ import annotations

import argparse
import functools
import importlib

from mazeplan.cli.parser import defer

#: Suite name -> (module providing ``add_arguments`` and ``run``, what it measures).
SUITES: dict[str, tuple[str, str]] = {
    "solvers": ("mazeplan.bench.solvers", "mazeplan's solvers against the peers and the BFS bound, size by size"),
    "batch": ("mazeplan.bench.batching", "K design points of one maze, solved together against one by one"),
    "tuner": ("mazeplan.bench.tuner.benchmark", "how fast each tuning strategy finds a near-best design, on the "
              "drawn suites of benchmarks/tuner/RULES.md (its second rule; the first rule's runs are kept as data)"),
    "tuner-ask": ("mazeplan.bench.tuner.ask", "how long one step of the ordinal tuner takes"),
}


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add ``bench`` with one sub-parser per suite."""
    p = sub.add_parser("bench", help="run a benchmark suite (" + ", ".join(SUITES) + ")")
    suites = p.add_subparsers(dest="suite", required=True, metavar="SUITE")
    for name, (module, what) in SUITES.items():
        sp = suites.add_parser(name, help=what, description=f"The {name} benchmark: {what}.")
        defer(sp, functools.partial(_suite_arguments, module))
        sp.set_defaults(handler=bench, suite_module=module)


def _suite_arguments(module: str, parser: argparse.ArgumentParser) -> None:
    importlib.import_module(module).add_arguments(parser)


def bench(args: argparse.Namespace) -> int:
    """Run the chosen suite."""
    return int(importlib.import_module(args.suite_module).run(args))
