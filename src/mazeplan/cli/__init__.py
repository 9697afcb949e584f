"""The ``mazeplan`` command: one thin handler per subcommand over the public API.

Each subcommand lives in its own module with ``register(subparsers)``, which adds its parser
and sets ``handler`` (a function of the parsed arguments returning an exit code). Registering
imports nothing heavy (numba, scipy, scikit-learn, Optuna, matplotlib): handlers import what they
use, so ``mazeplan --help`` starts fast.

Exit codes: 0 success; 1 the command ran but its result failed (``solve``: the path does not
reach the goal; ``paper``: an experiment failed); 2 bad input (one line ``mazeplan: error: ...``);
130 interrupted (Ctrl-C); 141 the reader of the output went away (broken pipe); 143 terminated
(SIGTERM). Interrupted and terminated runs stop cleanly: what a study store holds stays intact.
"""

from __future__ import annotations

import argparse
import contextlib
import errno
import os
import signal
import sys
import warnings
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from types import FrameType
from typing import Any

from mazeplan.cli import bench_command, maze_commands, paper_command, solve_command, study_command, tune_command
from mazeplan.cli.parser import Parser, one_line
from mazeplan.errors import MazeplanError

COMMAND_MODULES = [maze_commands, solve_command, paper_command, tune_command, study_command, bench_command]


#: Errors of a write to standard output that cannot succeed (a full disk, ``/dev/full``, a quota, an I/O error).
_FULL = {errno.ENOSPC, errno.EDQUOT, errno.EFBIG, errno.EIO}


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised where the program is so that it stops as cleanly as after Ctrl-C."""


class _Version(argparse.Action):
    """``--version``: the installed version, looked up only when asked (``importlib.metadata`` costs tens of
    milliseconds, which every other command would pay at start-up)."""

    def __init__(self, option_strings: list[str], dest: str = argparse.SUPPRESS, **kwargs: Any) -> None:
        super().__init__(option_strings, dest=dest, default=argparse.SUPPRESS, nargs=0,
                         help="show mazeplan's version and exit")

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace, values: Any,
                 option_string: str | None = None) -> None:
        from importlib.metadata import version

        parser._print_message(f"mazeplan {version('mazeplan')}\n", sys.stdout)
        parser.exit()


def build_parser() -> Parser:
    """The argument parser with every subcommand."""
    parser = Parser(prog="mazeplan", description="Plan paths on grid maps with dynamic programming "
                    "and tune the planner's reward design.")
    parser.add_argument("--version", action=_Version)
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for module in COMMAND_MODULES:
        module.register(sub)
    return parser


def _terminate(signum: int, frame: FrameType | None) -> None:
    raise Terminated


@contextmanager
def _command_line() -> Iterator[None]:
    """SIGTERM raises :class:`Terminated`; warnings print as one line ``mazeplan: warning: ...``."""
    format_warning = warnings.formatwarning
    warnings.formatwarning = lambda message, *args, **kwargs: f"mazeplan: warning: {message}\n"
    old = signal.signal(signal.SIGTERM, _terminate) if _main_thread() else None
    try:
        yield
    finally:
        warnings.formatwarning = format_warning
        if old is not None:
            signal.signal(signal.SIGTERM, old)


def _main_thread() -> bool:
    import threading

    return threading.current_thread() is threading.main_thread()


def _say(line: str) -> None:
    """``line`` on stderr; a stderr that cannot be written (``2> /dev/full``) leaves the exit code to tell."""
    with contextlib.suppress(OSError, ValueError):
        print(line, file=sys.stderr)


def _quiet_stdout() -> None:
    """Point stdout at /dev/null so that flushing it at exit raises no second broken pipe."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command; errors in the input print one line and return exit code 2."""
    with _command_line():
        try:
            try:
                args = build_parser().parse_args(argv)
            except SystemExit:  # --help, --version or a bad argument, printed: the output must not be lost
                sys.stdout.flush()
                raise
            code = int(args.handler(args))
            sys.stdout.flush()  # here, where a closed pipe or a full disk is caught, not at exit
            return code
        except MazeplanError as err:
            _say(f"mazeplan: error: {one_line(str(err))}")
            return 2
        except BrokenPipeError:
            _quiet_stdout()
            return 141
        except OSError as err:
            if err.errno not in _FULL:  # files are written by files.write_atomic, whose errors are MazeplanErrors
                raise
            _quiet_stdout()
            _say(f"mazeplan: error: cannot write the output ({err.strerror or err})")
            return 2
        except Terminated:
            _say("mazeplan: terminated")
            return 143
        except KeyboardInterrupt:
            _say("mazeplan: interrupted")
            return 130


if __name__ == "__main__":
    sys.exit(main())
