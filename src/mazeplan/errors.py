"""The exception types that mazeplan raises for bad input (all of them are :class:`MazeplanError`)."""

from __future__ import annotations


class MazeplanError(ValueError):
    """Bad input: a malformed file, an unreachable goal, a parameter out of range.

    The message names what is wrong and where (file and line when there is one), so the
    command line can print it as one line.
    """


class FormatError(MazeplanError):
    """A maze or scenario file that does not follow its format.

    Args:
        message: What was expected.
        source: The file name (or ``"<string>"``).
        line: The 1-based line number, or None when the whole file is at fault.
    """

    def __init__(self, message: str, source: str = "<string>", line: int | None = None):
        self.source = source
        self.line = line
        where = source if line is None else f"{source}, line {line}"
        super().__init__(f"{where}: {message}")


class IllPosedError(MazeplanError):
    """Rewards under which the values are infinite, undefined, or too large for a float
    (:func:`mazeplan.solve.wellposed.check_well_posed`)."""
