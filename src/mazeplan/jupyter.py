"""How mazeplan's objects show themselves in Jupyter, without importing matplotlib until a notebook asks.

:class:`~mazeplan.maze.Maze` and :class:`~mazeplan.planning.Plan` draw a PNG, :class:`~mazeplan.solve.Solution`
and the tuner's :class:`~mazeplan.tune.study.StudyResult` an HTML table; they get their ``_repr_*_`` method
from a mixin here, and the drawing is :mod:`mazeplan.plot.notebook`'s. The import inside :func:`_notebook` is the
one import in mazeplan that runs up the layers (``docs/architecture.md``; the layer test allows it here only).
"""

from __future__ import annotations

from types import ModuleType


def _notebook() -> ModuleType:
    from mazeplan.plot import notebook  # the documented upward import: drawing is done only when Jupyter asks

    return notebook


class NotebookPNG:
    """Mixin: Jupyter shows the object as :func:`mazeplan.plot.notebook.png` draws it."""

    __slots__ = ()

    def _repr_png_(self) -> bytes:
        return bytes(_notebook().png(self))


class NotebookHTML:
    """Mixin: Jupyter shows the object as the table :func:`mazeplan.plot.notebook.html` writes."""

    __slots__ = ()

    def _repr_html_(self) -> str:
        return str(_notebook().html(self))
