"""``mazeplan paper``: reproduce the paper's experiments and write the report."""

from __future__ import annotations

import argparse
from pathlib import Path

from mazeplan.cli.parser import defer


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add ``paper`` (its options, which list the experiments, are added when it is used)."""
    p = sub.add_parser("paper", help="reproduce every experiment and figure of the paper as a report")
    defer(p, _paper_options)
    p.set_defaults(handler=paper)


def _paper_options(p: argparse.ArgumentParser) -> None:
    from mazeplan.experiments.paper import EXPERIMENTS

    p.add_argument("--out", default="out/paper", help="report folder, written there: report.html, report.md, "
                   "figures/, data/ (default out/paper, relative to the current folder)")
    p.add_argument("--quick", action="store_true", help="small mazes and budgets, the recorded tuner benchmark "
                   "(under a minute); without it the full run also reruns the tuner benchmark, reading and writing "
                   "its ground-truth cache in benchmarks/tuner relative to the current folder")
    p.add_argument("--seed", type=int, default=0, help="seed of the first maze of each kind and of the tuner "
                   "(default 0)")
    p.add_argument("--only", nargs="+", choices=sorted(EXPERIMENTS), help="run only these experiments")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def paper(args: argparse.Namespace) -> int:
    """Run, write the report, exit 1 if any experiment failed."""
    from mazeplan.experiments.config import PaperConfig
    from mazeplan.experiments.paper import run_paper

    config = PaperConfig.quick(args.seed) if args.quick else PaperConfig(seed=args.seed)
    sections, files = run_paper(config, Path(args.out), args.only, progress=not args.no_progress)
    failed = [s.key for s in sections if s.error]
    for s in sections:
        print(f"{'FAILED' if s.error else 'ok':6s} {s.key:16s} {s.data.get('seconds', 0):7.1f} s"
              + (f"  {s.error}" if s.error else ""))
    print(f"report: {files['html']} and {files['markdown']}")
    return 1 if failed else 0
