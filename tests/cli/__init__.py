"""Tests of the command line; :func:`call` runs one command in-process."""

from mazeplan.cli import main


def call(capsys, *argv):  # type: ignore[no-untyped-def]
    """``main(argv)`` -> (exit code, stdout, stderr); argparse's exit is an exit code too."""
    try:
        code = main([str(a) for a in argv])
    except SystemExit as stop:
        code = int(stop.code or 0)
    out, err = capsys.readouterr()
    return code, out, err
