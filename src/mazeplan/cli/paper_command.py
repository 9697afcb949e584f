"""``mazeplan paper``: reproduce the paper's experiments and write the report."""

from __future__ import annotations

import argparse
import shlex
import sys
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
                   "figures/, data/ (default out/paper, relative to the current folder); the report is written "
                   "beside it (.NAME.staging-RANDOM) and moved in whole when complete, and a second run writing to the "
                   "same folder is refused (.NAME.lock)")
    p.add_argument("--quick", action="store_true", help="small mazes and budgets, the recorded tuner benchmark "
                   "(about 45 s on 2 cores; the first run after an install also compiles the solver kernels, about "
                   "20 s more, once); without it the full run also reruns the tuner benchmark with the shipped model, "
                   "reading and writing its ground-truth cache in benchmarks/tuner/v2 relative to the current folder")
    p.add_argument("--seed", type=int, default=0, help="seed of the first maze of each kind and of the tuner "
                   "(default 0)")
    p.add_argument("--only", nargs="+", choices=sorted(EXPERIMENTS), help="run only these experiments; the "
                   "other sections of the report already in --out are kept, each marked as kept")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--force", action="store_true", help="write into an existing folder that holds files but no "
                   "report")


def paper(args: argparse.Namespace) -> int:
    """Run, write the report, exit 1 if any experiment failed."""
    from mazeplan.experiments.config import PaperConfig
    from mazeplan.experiments.paper import run_paper

    out = check_report_folder(Path(args.out), args.force)
    config = PaperConfig.quick(args.seed) if args.quick else PaperConfig(seed=args.seed)
    command = shlex.join(["mazeplan", "paper", *(["--quick"] if args.quick else []), "--seed", str(args.seed),
                          *(["--only", *args.only] if args.only else []), "--out", str(args.out)])
    try:
        sections, files = run_paper(config, out, args.only, progress=not args.no_progress, command=command)
    except KeyboardInterrupt:
        if (out / "report.html").is_file():
            print(f"mazeplan: the experiments that finished are in {out / 'report.html'} (a partial report)",
                  file=sys.stderr)
        raise
    failed = [s.key for s in sections if s.error]
    for s in sections:
        print(f"{'FAILED' if s.error else 'ok':6s} {s.key:16s} {s.data.get('seconds', 0):7.1f} s"
              + (f"  {s.error}" if s.error else ""))
    print(f"report: {files['html']} and {files['markdown']}")
    return 1 if failed else 0


def check_report_folder(out: Path, force: bool) -> Path:
    """``out`` if the report can be written there, checked before the work (minutes of it): a folder that
    is missing, empty or holds an earlier report (``data/meta.json``); another folder with files only with
    ``force``; never a file. The report is staged beside it, so its parent (made now if missing) must be
    writable too."""
    import tempfile

    from mazeplan.errors import MazeplanError

    if out.exists() and not out.is_dir():
        raise MazeplanError(f"--out {out}: is a file, not a folder; the report is a folder (report.html, "
                            "figures/, data/)")
    if out.is_dir() and not force and any(out.iterdir()) and not (out / "data" / "meta.json").is_file():
        raise MazeplanError(f"--out {out}: the folder holds files and no earlier report; kept (give another "
                            "folder, or --force to write the report into it)")
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        for folder in (out.parent, out) if out.is_dir() else (out.parent,):
            with tempfile.TemporaryFile(dir=folder):
                pass
    except OSError as err:
        raise MazeplanError(f"--out {out}: cannot write the report there ({err.strerror or err})") from None
    return out
