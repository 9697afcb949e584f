"""The command line's argument parser: one-line errors, negative numbers as values, lazy options.

:class:`Parser` differs from :class:`argparse.ArgumentParser` in three ways:

- a bad argument prints one line, ``mazeplan: error: ...``, and exits with code 2 (no usage block);
- ``--opt=--`` gives ``--opt`` the value ``--`` (Python 3.11 would give it an empty list);
- a value that starts with a minus sign and reads as a number or a cell (``-1``, ``-1e308``,
  ``-inf``, ``-1,1``) is taken as a value after a space too, not as an unknown option;
- a subcommand can :func:`defer` adding its options until it is used or its help shown,
  so that ``mazeplan --help`` imports nothing heavy.
"""

from __future__ import annotations

import argparse
import contextlib
import re
import sys
from collections.abc import Callable, Sequence
from typing import Any, NoReturn

#: Arguments read as values even after a space: numbers (with exponents, inf, nan) and ``R,C`` cells.
NEGATIVE_VALUE = re.compile(r"^-(?:\d|\.\d|inf|infinity|nan)[\w.,+-]*$", re.IGNORECASE)


def one_line(text: str) -> str:
    """``text`` with every character that could break or hide a line (newlines, ``\\r``, other control
    and separator characters) escaped, so that a message stays one visible line.

    Example:
        >>> one_line("bad\\rname\\nhere")
        'bad\\\\rname\\\\nhere'
    """
    return "".join(c if c.isprintable() or c == " " else c.encode("unicode_escape").decode("ascii") for c in text)


class Parser(argparse.ArgumentParser):
    """An argument parser with one-line errors and deferred options (sub-parsers are Parsers too).

    Example:
        >>> p = Parser(prog="demo")
        >>> _ = p.add_argument("--start")
        >>> defer(p, lambda q: q.add_argument("--gamma", type=float))
        >>> p.parse_args(["--start", "-1,1", "--gamma", "-inf"])
        Namespace(start='-1,1', gamma=-inf)
    """

    def __init__(self, *args: Any, **kwargs: Any):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = NEGATIVE_VALUE
        self._deferred: list[Callable[[argparse.ArgumentParser], object]] = []

    def _complete(self) -> None:
        while self._deferred:
            self._deferred.pop(0)(self)

    def parse_known_args(self, args: Sequence[str] | None = None,  # type: ignore[override]
                         namespace: argparse.Namespace | None = None) -> tuple[argparse.Namespace, list[str]]:
        self._complete()
        known, extras = super().parse_known_args(args, namespace)
        if extras and " " in self.prog:  # a subcommand's parser: name it, not the top, as the one to ask
            self.error(f"unrecognized arguments: {' '.join(extras)}")
        return known, extras

    def format_usage(self) -> str:
        self._complete()
        return super().format_usage()

    def format_help(self) -> str:
        self._complete()
        return super().format_help()

    def _get_values(self, action: argparse.Action, arg_strings: list[str]) -> Any:
        # Python 3.11's argparse drops the value of ``--opt=--`` and hands the option an empty list
        # (a float option then fails deep inside the program): take "--" as the value it is.
        if action.nargs is None and arg_strings == ["--"]:
            return self._get_value(action, "--")
        return super()._get_values(action, arg_strings)

    def _print_message(self, message: str, file: Any = None) -> None:
        # argparse drops an OSError here (``--help > /dev/full`` exited 0 with its help lost): let it reach main
        if message:
            (file if file is not None else sys.stdout).write(message)

    def error(self, message: str) -> NoReturn:
        """Print ``mazeplan: error: PROG: MESSAGE (see PROG --help)`` and exit with code 2."""
        where = self.prog.removeprefix("mazeplan").strip()
        line = one_line(f"mazeplan: error: {where + ': ' if where else ''}{message}")
        self.exit(2, f"{line} (see '{self.prog} --help')\n")

    def exit(self, status: int = 0, message: str | None = None) -> NoReturn:
        if message:
            with contextlib.suppress(OSError, ValueError):  # stderr closed: the exit code still tells
                sys.stderr.write(message)
        raise SystemExit(status)


def defer(parser: argparse.ArgumentParser, add: Callable[[argparse.ArgumentParser], object]) -> None:
    """Call ``add(parser)`` (which adds options) only when ``parser`` parses or formats its help.

    A plain :class:`argparse.ArgumentParser` gets its options at once.
    """
    if isinstance(parser, Parser):
        parser._deferred.append(add)
    else:
        add(parser)
