"""Convergence pictures: residual against iteration, and cost against gamma."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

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


def plot_residuals(curves: Sequence[ResidualCurve], ax: Axes | None = None, by: str = "iterations") -> Axes:
    """Residual (log scale) against iterations or sweeps, one line per solver."""
    ax = ax or Figure(figsize=(6, 4)).add_subplot()
    for curve in curves:
        x = curve.iterations if by == "iterations" else curve.sweeps
        ax.semilogy(x, np.maximum(curve.residuals, 1e-16), marker="o" if len(x) < 40 else None, ms=3,
                    label=curve.label)
    ax.set_xlabel("iteration" if by == "iterations" else "Bellman sweeps")
    ax.set_ylabel("residual (max change)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    return ax


def plot_against_gamma(gammas: Sequence[float], series: Mapping[str, Sequence[float]], ylabel: str,
                       ax: Axes | None = None, log: bool = True) -> Axes:
    """One line per solver of a cost (iterations, seconds) against gamma."""
    ax = ax or Figure(figsize=(6, 4)).add_subplot()
    for label, ys in series.items():
        ax.plot(gammas, ys, marker="o", label=label)
    if log:
        ax.set_yscale("log")
    ax.set_xlabel("discount factor gamma")
    ax.set_ylabel(ylabel)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    return ax
