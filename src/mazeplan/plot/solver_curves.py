"""Convergence pictures: residual against iteration, and cost against gamma."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.ticker import NullLocator

from mazeplan.plot.style import series_style
from mazeplan.solve import Solution


@dataclass(frozen=True)
class ResidualCurve:
    """One solver's residual after each iteration, against iterations and cumulative sweeps."""

    label: str
    iterations: np.ndarray  # [n] 1..n
    sweeps: np.ndarray  # [n] cumulative Bellman sweeps at each iteration
    residuals: np.ndarray  # [n]


def residual_curve(label: str, solution: Solution) -> ResidualCurve:
    """The curve of one solution, its sweeps spread evenly over its iterations.

    Example:
        >>> from mazeplan import GridMDP, ValueIteration, parse_text
        >>> c = residual_curve("vi", ValueIteration().solve(GridMDP(parse_text("S..G"), gamma=0.9)))
        >>> bool(len(c.iterations) == len(c.residuals) == c.iterations[-1])
        True
    """
    n = len(solution.residuals)
    per_iteration = solution.sweeps / max(n, 1)
    return ResidualCurve(label, np.arange(1, n + 1), per_iteration * np.arange(1, n + 1),
                         np.asarray(solution.residuals, dtype=float))


#: An iteration axis reaching this far (two decades) is drawn on a log scale.
LOG_FROM = 100


def plot_residuals(curves: Sequence[ResidualCurve], ax: Axes | None = None, by: str = "iterations") -> Axes:
    """Residual (log scale) against iterations or sweeps, one line per solver; the sweeps axis is
    logarithmic, the iterations axis too once it reaches :data:`LOG_FROM`."""
    ax = ax or Figure(figsize=(7, 4.5), layout="constrained").add_subplot()
    for i, curve in enumerate(curves):
        x = curve.iterations if by == "iterations" else curve.sweeps
        style = series_style(i)
        if len(x) >= 40:
            style["markevery"] = max(len(x) // 20, 1)
        ax.plot(x, np.maximum(curve.residuals, 1e-16), label=curve.label, **style)  # type: ignore[arg-type]
    ax.set_yscale("log")
    longest = max((float(np.max(c.iterations if by == "iterations" else c.sweeps, initial=1)) for c in curves),
                  default=1.0)
    log_x = by != "iterations" or longest >= LOG_FROM
    if log_x:  # e.g. from a handful of sweeps (exact evaluation) to thousands (index-order VI)
        ax.set_xscale("log")
    ax.set_xlabel(("iteration" if by == "iterations" else "Bellman sweeps") + (" (log scale)" if log_x else ""))
    ax.set_ylabel("residual (max change)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    return ax


def plot_against_gamma(gammas: Sequence[float], series: Mapping[str, Sequence[float]], ylabel: str,
                       ax: Axes | None = None, log: bool = True) -> Axes:
    """One line per solver of a cost (iterations, seconds) against gamma, placed at 1 / (1 - gamma)
    on a log axis (so 0.99, 0.995 and 0.999 do not crowd at the right edge)."""
    ax = ax or Figure(figsize=(7, 4.5), layout="constrained").add_subplot()
    x = 1.0 / (1.0 - np.asarray(gammas, dtype=float))
    for i, (label, ys) in enumerate(series.items()):
        ax.plot(x, ys, label=label, **series_style(i))  # type: ignore[arg-type]
    if log:
        ax.set_yscale("log")
    ax.set_xscale("log")
    ax.set_xticks(x, [f"{g:g}" for g in gammas])
    ax.xaxis.set_minor_locator(NullLocator())
    ax.set_xlabel("discount factor gamma (at 1 / (1 - gamma), log scale)")
    ax.set_ylabel(ylabel)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    return ax
