"""Convergence pictures: residual against iteration, and cost against gamma."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.ticker import NullLocator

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


#: One (marker, line style) per series, so that no series hides another where they coincide.
SERIES_STYLES = (("o", "-"), ("s", "--"), ("^", "-."), ("D", ":"), ("v", (0, (5, 1, 1, 1))), ("x", (0, (1, 1))))


def series_style(i: int) -> dict[str, object]:
    """Matplotlib keywords of series ``i``: its marker, line style, and a marker size that shrinks
    with ``i`` so that a later series shows inside an earlier one at the same point.

    Example:
        >>> series_style(0)["marker"], series_style(1)["linestyle"]
        ('o', '--')
    """
    marker, line = SERIES_STYLES[i % len(SERIES_STYLES)]
    return {"marker": marker, "linestyle": line, "markersize": max(9.0 - 1.2 * i, 3.0), "markerfacecolor": "none",
            "markeredgewidth": 1.3}


def plot_residuals(curves: Sequence[ResidualCurve], ax: Axes | None = None, by: str = "iterations") -> Axes:
    """Residual (log scale) against iterations or sweeps (both log scale), one line per solver."""
    ax = ax or Figure(figsize=(7, 4.5), layout="constrained").add_subplot()
    for i, curve in enumerate(curves):
        x = curve.iterations if by == "iterations" else curve.sweeps
        style = series_style(i)
        if len(x) >= 40:
            style["markevery"] = max(len(x) // 20, 1)
        ax.plot(x, np.maximum(curve.residuals, 1e-16), label=curve.label, **style)  # type: ignore[arg-type]
    ax.set_yscale("log")
    if by != "iterations":
        ax.set_xscale("log")  # from a handful of sweeps (exact evaluation) to thousands (index-order VI)
    ax.set_xlabel("iteration" if by == "iterations" else "Bellman sweeps (log scale)")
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
