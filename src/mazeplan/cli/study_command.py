"""``mazeplan study``: show, plot, open in optuna-dashboard, and convert a store of the format before."""

from __future__ import annotations

import argparse
import json

from mazeplan.errors import MazeplanError


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add ``study`` and its actions."""
    s = sub.add_parser("study", help="inspect a study storage (what tune --store or --storage wrote)")
    ss = s.add_subparsers(dest="study_command", required=True, metavar="ACTION")
    show = ss.add_parser("show", help="print the top design points (R0..R11) of each study")
    show.add_argument("store", help="study storage (FILE or sqlite:///FILE)")
    show.add_argument("--top", type=int, default=12, help="how many design points (default 12)")
    show.add_argument("--json", action="store_true", help="print JSON")
    show.set_defaults(handler=study_show)

    plot = ss.add_parser("plot", help="draw each study's optimization history, parallel coordinates over the knobs, "
                         "parameter importances (Optuna's) and the spider plot of R0..R11")
    plot.add_argument("store", help="study storage (FILE or sqlite:///FILE)")
    plot.add_argument("-o", "--out", required=True, metavar="DIR", help="folder for the PNG files (made if missing)")
    plot.set_defaults(handler=study_plot)

    dash = ss.add_parser("dashboard", help="open the storage in optuna-dashboard on 127.0.0.1 (the [dashboard] "
                         "extra), read-only: it shows the trials stored when it started, unless a tune was writing")
    dash.add_argument("store", help="study storage (FILE or sqlite:///FILE)")
    dash.add_argument("--port", type=int, default=8080, help="port on 127.0.0.1 (default 8080)")
    dash.set_defaults(handler=study_dashboard)

    mig = ss.add_parser("migrate", help="convert a store of the format mazeplan wrote before it used Optuna's "
                        "storage (once)")
    mig.add_argument("old", metavar="OLD", help="store of the format before (left as it is)")
    mig.add_argument("new", metavar="NEW", help="new study storage file to write (must not exist)")
    mig.set_defaults(handler=study_migrate)


def study_show(args: argparse.Namespace) -> int:
    """Print each study's top design points as a table."""
    from mazeplan.limits import check_count
    from mazeplan.tune.study_summary import stored_studies

    check_count("--top", args.top)
    studies = stored_studies(args.store, args.top)
    if args.json:
        print(json.dumps([s.to_dict() for s in studies]))
        return 0
    for s in studies:
        print("\n".join(s.lines()))
    return 0


def study_plot(args: argparse.Namespace) -> int:
    """Draw the figures of every study into ``--out``."""
    from pathlib import Path

    from mazeplan.plot.study import draw_study
    from mazeplan.tune.store.storage import StudyStorage

    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise MazeplanError(f"-o {out}: not a folder")
    with StudyStorage(args.store, read_only=True) as storage:
        studies = storage.studies()
        if not studies:
            raise MazeplanError(f"{args.store}: the storage holds no studies")
        out.mkdir(parents=True, exist_ok=True)
        for k, (sid, info) in enumerate(studies):
            drawn = draw_study(storage, sid, info, out / f"study{k}")
            print(f"{info.name}: " + ", ".join(str(p) for p in drawn.files)
                  + "".join(f"\n  not drawn: {why}" for why in drawn.skipped))
    return 0


def study_dashboard(args: argparse.Namespace) -> int:
    """Serve the storage with optuna-dashboard on 127.0.0.1 until Ctrl-C."""
    from mazeplan.tune.store.storage import StudyStorage

    if not 0 < args.port < 65536:
        raise MazeplanError(f"--port {args.port}: must be 1 to 65535")
    try:
        import optuna_dashboard
    except ImportError:
        raise MazeplanError("study dashboard needs optuna-dashboard: pip install 'mazeplan[dashboard]'") from None
    with StudyStorage(args.store, read_only=True) as storage:
        if not storage.studies():
            raise MazeplanError(f"{args.store}: the storage holds no studies")
        print(f"optuna-dashboard of {args.store} at http://127.0.0.1:{args.port}/ (Ctrl-C stops it)", flush=True)
        optuna_dashboard.run_server(storage.optuna_storage, host="127.0.0.1", port=args.port)
    return 0


def study_migrate(args: argparse.Namespace) -> int:
    """Convert an old-format store into a new study storage."""
    from mazeplan.tune.store.migrate import migrate
    from mazeplan.tune.store.storage import storage_path

    done = migrate(storage_path(args.old), storage_path(args.new))
    print(f"wrote {args.new}: {done.studies} studies, {done.trials} trials from {args.old} (left as it was)")
    return 0
