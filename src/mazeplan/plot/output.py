"""Writing figures: PNG or SVG chosen by the file's suffix."""

from __future__ import annotations

import io
import os
from pathlib import Path as FilePath

import matplotlib
from matplotlib.axes import Axes
from matplotlib.figure import Figure, SubFigure
from matplotlib.text import Text

from mazeplan.errors import MazeplanError
from mazeplan.files import write_atomic
from mazeplan.planning import Plan
from mazeplan.plot._draw import root_figure
from mazeplan.plot.heatmap import heatmap_data, hidden_goal_grid, plot_value_heatmap

#: Suffixes :func:`save_figure` writes, and the format of each.
FORMATS = {".png": "png", ".svg": "svg"}
#: Resolution of PNG output.
PNG_DPI = 150


def smallest_text_points(fig: Figure) -> float:
    """The font size, in points, of the smallest visible non-empty text of ``fig`` (titles, labels,
    tick labels, legends, annotations); ``inf`` when it has none. At :data:`PNG_DPI` it is
    ``points * PNG_DPI / 72`` pixels tall in the PNG.

    Example:
        >>> fig = Figure()
        >>> ax = fig.add_subplot()
        >>> _ = ax.set_title("t", fontsize=14), ax.set_xticks([0, 1], ["a", "b"], fontsize=7)
        >>> smallest_text_points(fig)
        7.0
    """
    fig.draw_without_rendering()  # tick labels exist once the figure is laid out
    sizes = [t.get_fontsize() for t in fig.findobj(Text) if t.get_visible() and t.get_text().strip()
             and (t.axes is None or t.axes.get_visible())]
    return float(min(sizes, default=float("inf")))


def save_figure(fig: Figure | SubFigure | Axes, path: str | os.PathLike[str]) -> FilePath:
    """Write ``fig`` (or the figure of an Axes) to ``path`` as PNG or SVG, creating parent folders.

    SVG output is reproducible (no date, fixed ids), PNG is written at ``PNG_DPI``.

    Args:
        fig: The figure, or any of its subfigures or axes.
        path: Where to write; its suffix (``.png`` or ``.svg``, any case) picks the format.

    Returns:
        The path written.

    Raises:
        MazeplanError: On another suffix, or when the file cannot be written.

    Example:
        >>> import tempfile, pathlib
        >>> from matplotlib.figure import Figure
        >>> fig = Figure()
        >>> _ = fig.add_subplot().plot([0, 1], [1, 0])
        >>> with tempfile.TemporaryDirectory() as tmp:
        ...     out = save_figure(fig, pathlib.Path(tmp) / "sub" / "line.svg")
        ...     out.name, out.stat().st_size > 0
        ('line.svg', True)
    """
    target = FilePath(path)
    fmt = FORMATS.get(target.suffix.lower())
    if fmt is None:
        raise MazeplanError(f"cannot write figure {str(target)!r}: expected a .png or .svg file name, "
                            f"got suffix {target.suffix!r}")
    root: object = fig
    if isinstance(fig, Axes):
        root = root_figure(fig)
    while isinstance(root, SubFigure):
        root = root.figure
    if not isinstance(root, Figure):
        raise MazeplanError("save_figure: the axes belong to no figure")
    buf = io.BytesIO()
    with matplotlib.rc_context({"svg.hashsalt": "mazeplan", "svg.fonttype": "path"}):
        if fmt == "svg":
            root.savefig(buf, format="svg", bbox_inches="tight", metadata={"Date": None})
        else:
            root.savefig(buf, format="png", dpi=PNG_DPI, bbox_inches="tight")
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise MazeplanError(f"cannot write figure {str(target)!r}: {err.strerror or err}") from None
    write_atomic(target, buf.getvalue())
    return target


def is_figure(path: str | os.PathLike[str]) -> bool:
    """Whether ``path`` holds a figure as :func:`save_figure` writes them (a PNG or SVG that Matplotlib
    wrote: it names itself in the file), so that a photo or a map image is never taken for one.

    Example:
        >>> import tempfile, pathlib
        >>> from matplotlib.figure import Figure
        >>> tmp = pathlib.Path(tempfile.mkdtemp())
        >>> is_figure(save_figure(Figure(), tmp / "f.png")), is_figure(tmp / "none.png")
        (True, False)
    """
    p = FilePath(path)
    if p.suffix.lower() not in FORMATS or not p.is_file():
        return False
    with p.open("rb") as f:
        head = f.read(1 << 16)
    looks = head.startswith(b"\x89PNG\r\n\x1a\n") if p.suffix.lower() == ".png" else b"<svg" in head
    return looks and b"Matplotlib" in head


def save_plan_figure(plan: Plan, path: str | os.PathLike[str], title: str | None = None,
                     arrows: bool | None = None) -> FilePath:
    """Draw one plan's value heatmap with its path and save it (PNG or SVG by suffix), the cells the
    discount hides the goal from hatched (:func:`~mazeplan.plot.heatmap.hidden_goal_grid`).

    Args:
        plan: From :func:`mazeplan.planning.plan`.
        path: Output file, ``.png`` or ``.svg``.
        title: Axes title (default: maze name and gamma).
        arrows: Policy arrows, as in :func:`~mazeplan.plot.heatmap.plot_value_heatmap`.

    Returns:
        The path written.

    Example:
        >>> import tempfile, pathlib
        >>> from mazeplan import parse_text
        >>> from mazeplan.planning import plan
        >>> with tempfile.TemporaryDirectory() as tmp:
        ...     save_plan_figure(plan(parse_text("S.b\\n..G")), pathlib.Path(tmp) / "plan.png").suffix
        '.png'
    """
    ax = plot_value_heatmap(heatmap_data(plan), path=plan.path, arrows=arrows, title=title,
                            hidden=hidden_goal_grid(plan))
    return save_figure(ax, path)
