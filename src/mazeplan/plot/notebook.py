"""How mazeplan's objects show themselves in Jupyter: PNG figures and HTML tables.

:class:`~mazeplan.maze.Maze`, :class:`~mazeplan.planning.Plan`, :class:`~mazeplan.solve.Solution`
and the tuner's :class:`~mazeplan.tune.study.StudyResult` reach :func:`png` / :func:`html` through the mixins
of :mod:`mazeplan.jupyter`, so matplotlib is imported only when a notebook asks.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from html import escape
from typing import Any

import numpy as np
from matplotlib.axes import Axes

from mazeplan.errors import MazeplanError
from mazeplan.maze import Maze
from mazeplan.planning import Plan
from mazeplan.plot._draw import root_figure
from mazeplan.plot.heatmap import heatmap_data, plot_value_heatmap
from mazeplan.plot.path import PathPlotData, draw_path_plot
from mazeplan.solve import Solution
from mazeplan.tune.study import StudyResult

#: Resolution of notebook figures (lower than files': they are only looked at).
NOTEBOOK_DPI = 80


def axes_png(ax: Axes) -> bytes:
    """The figure holding ``ax`` as PNG bytes.

    Example:
        >>> from matplotlib.figure import Figure
        >>> axes_png(Figure().add_subplot())[:8]
        b'\\x89PNG\\r\\n\\x1a\\n'
    """
    fig = root_figure(ax)
    if fig is None:
        raise MazeplanError("axes_png: the axes belong to no figure")
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=NOTEBOOK_DPI, bbox_inches="tight")
    return buf.getvalue()


def maze_png(maze: Maze) -> bytes:
    """The maze's terrain with its start and goal, as PNG.

    Example:
        >>> from mazeplan import parse_text
        >>> maze_png(parse_text("S.b\\n..G"))[:4]
        b'\\x89PNG'
    """
    data = PathPlotData(maze.terrain, maze.legend, maze.start, maze.goal, (), (), (), maze.name)
    return axes_png(draw_path_plot(data))


def plan_png(plan: Plan) -> bytes:
    """The plan's value heatmap with policy arrows and the greedy path, as PNG."""
    return axes_png(plot_value_heatmap(heatmap_data(plan), path=plan.path))


def html_table(header: Sequence[str], rows: Sequence[Sequence[Any]], caption: str = "") -> str:
    """A small HTML table, every cell escaped.

    Example:
        >>> html_table(["a"], [[1], ["<b>"]])
        '<table><thead><tr><th>a</th></tr></thead><tbody><tr><td>1</td></tr><tr><td>&lt;b&gt;</td></tr></tbody></table>'
    """
    head = "".join(f"<th>{escape(str(h))}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{escape(str(v))}</td>" for v in row) + "</tr>" for row in rows)
    cap = f"<caption>{escape(caption)}</caption>" if caption else ""
    return f"<table>{cap}<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def solution_html(sol: Solution) -> str:
    """A solver's result as a one-row summary table.

    Example:
        >>> from mazeplan import GridMDP, PolicyIteration, parse_text
        >>> "converged" in solution_html(PolicyIteration().solve(GridMDP(parse_text("S.G"))))
        True
    """
    finite = sol.values[np.isfinite(sol.values)]
    span = f"{finite.min():.4g} .. {finite.max():.4g}" if finite.size else "none finite"
    row = [sol.algorithm or "?", len(sol.values), sol.converged, sol.iterations, sol.sweeps,
           f"{sol.seconds:.3g}", span, int(np.count_nonzero(sol.unreachable))]
    return html_table(["algorithm", "states", "converged", "iterations", "sweeps", "seconds", "values",
                       "unreachable"], [row], caption="Solution")


def study_html(result: StudyResult, n: int = 12) -> str:
    """The top ``n`` design points of a tuner study result (``R0`` best), as in ``mazeplan study show``.

    Example:
        >>> from mazeplan import parse_text
        >>> from mazeplan.tune.scenario import Scenario
        >>> from mazeplan.tune.space import DesignSpace, Knob
        >>> from mazeplan.tune.strategies import GridSearch
        >>> from mazeplan.tune.study import create_study
        >>> space = DesignSpace([Knob("gamma", (0.9, 0.99))])
        >>> result = create_study(Scenario.default(parse_text("S.b.\\n....\\n...G")), space, GridSearch()).run()
        >>> study_html(result).count("<tr>")
        3
    """
    top = result.top(n)
    knobs = list(top[0].point) if top else []
    rows = [[f"R{k}", *(f"{t.point[name]:g}" for name in knobs), f"{t.outcome.success_probability:.4f}",
             f"{t.outcome.expected_true_cost:.4g}", t.outcome.path_steps, t.outcome.sweeps]
            for k, t in enumerate(top)]
    caption = (f"{len(result.trials)} trials: {result.evaluations} evaluations, {result.cache_hits} cache hits, "
               f"{result.seconds:.1f} s")
    return html_table(["rank", *knobs, "success", "true cost", "path steps", "sweeps"], rows, caption=caption)


def png(obj: object) -> bytes:
    """``obj`` (a Maze or a Plan) as Jupyter shows it.

    Example:
        >>> from mazeplan import parse_text
        >>> png(parse_text("S.G"))[:4]
        b'\\x89PNG'
    """
    if isinstance(obj, Maze):
        return maze_png(obj)
    if isinstance(obj, Plan):
        return plan_png(obj)
    raise MazeplanError(f"no notebook picture for a {type(obj).__name__}")


def html(obj: object) -> str:
    """``obj`` (a Solution or a tuner StudyResult) as the table Jupyter shows."""
    if isinstance(obj, Solution):
        return solution_html(obj)
    if isinstance(obj, StudyResult):
        return study_html(obj)
    raise MazeplanError(f"no notebook table for a {type(obj).__name__}")
