"""Tuner curves: anytime best-so-far regret per strategy, and the Pareto front of true cost
against planning cost. Data first (pure functions, tested by equality), thin renderers."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, cast

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.ticker import LogLocator, NullLocator

from mazeplan.plot.style import series_style

STRATEGY_COLORS = {"random": "#7f7f7f", "grid": "#bcbd22", "tpe": "#1f77b4", "ordinal": "#d62728"}


@dataclass(frozen=True)
class RegretCurve:
    """Median and quartiles over seeds of best-so-far regret after each evaluation.

    Attributes:
        x: Evaluations 1..n (or median seconds at each evaluation).  # [n]
        median: Median regret.  # [n]
        low: 25th percentile.  # [n]
        high: 75th percentile.  # [n]
    """

    x: np.ndarray
    median: np.ndarray
    low: np.ndarray
    high: np.ndarray


def regret_curve(runs: Sequence[Sequence[float]], times: Sequence[Sequence[float]] | None = None,
                 length: int | None = None) -> RegretCurve:
    """The curve of ``runs`` (one best-so-far regret list per seed; a run that stopped early keeps
    its last value). With ``times``, x is the median elapsed time at each evaluation.

    Example:
        >>> c = regret_curve([[1.0, 0.5, 0.0], [1.0, 0.0]])
        >>> c.x.tolist(), c.median.tolist()
        ([1, 2, 3], [1.0, 0.25, 0.0])
    """
    n = length or max(len(r) for r in runs)

    def pad(rows: Sequence[Sequence[float]]) -> np.ndarray:
        return np.array([list(r[:n]) + [r[-1] if len(r) else np.nan] * (n - len(r[:n])) for r in rows], float)

    grid = pad(runs)
    x = np.median(pad(times), axis=0) if times is not None else np.arange(1, n + 1)
    return RegretCurve(x, np.median(grid, axis=0), np.percentile(grid, 25, axis=0), np.percentile(grid, 75, axis=0))


def plot_regret_curves(curves: Mapping[str, RegretCurve], ax: Axes | None = None, xlabel: str = "evaluations",
                       title: str = "") -> Axes:
    """Draw one median line (a marker and line style per strategy, so none hides another) and
    quartile band per strategy (log x)."""
    if ax is None:
        ax = Figure(figsize=(5, 3.5)).add_subplot()
    for i, (name, c) in enumerate(curves.items()):
        color = STRATEGY_COLORS.get(name)
        style = {**series_style(i), "markevery": max(len(c.x) // 8, 1), "markersize": 6.0 - i}  # regret 0 shows
        ax.plot(c.x, c.median, label=name, color=color, lw=1.5, zorder=3 + i, **style)  # type: ignore[arg-type]
        ax.fill_between(c.x, c.low, c.high, color=color, alpha=0.2, lw=0)
    ax.set_xscale("log")
    ax.xaxis.set_major_locator(LogLocator(numticks=5))  # few ticks, no minor ones: a 12-panel figure
    ax.xaxis.set_minor_locator(NullLocator())  # saves in about half the time (tight bounding boxes)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("best-so-far regret")
    ax.set_ylim(-0.02, 1.02)
    if title:
        ax.set_title(title, fontsize=9)
    return ax




def thin(curve: RegretCurve, points: int = 80) -> RegretCurve:
    """The curve at about ``points`` evaluations spread evenly on a log scale (the first and
    last kept): what a log-x plot needs, at a fraction of the size.

    Example:
        >>> c = thin(regret_curve([[1.0] * 999 + [0.0]]), points=5)
        >>> c.x.tolist(), c.median.tolist()
        ([1, 6, 32, 178, 999, 1000], [1.0, 1.0, 1.0, 1.0, 1.0, 0.0])
    """
    n = len(curve.x)
    keep = np.unique(np.r_[np.round(np.geomspace(1, n, points)).astype(np.int64) - 1, n - 2, n - 1].clip(0, n - 1))
    return RegretCurve(curve.x[keep], curve.median[keep], curve.low[keep], curve.high[keep])


def curve_to_dict(curve: RegretCurve, digits: int = 4) -> dict[str, list[float]]:
    """JSON-ready lists (``x``, ``median``, ``low``, ``high``), rounded to ``digits`` significant digits."""
    return {k: [float(f"{v:.{digits}g}") for v in getattr(curve, k)] for k in ("x", "median", "low", "high")}


def curve_from_dict(d: Mapping[str, Sequence[float]]) -> RegretCurve:
    """Inverse of :func:`curve_to_dict`."""
    return RegretCurve(*(np.asarray(d[k], float) for k in ("x", "median", "low", "high")))


def benchmark_curves(per_maze: Sequence[Mapping[str, Any]], points: int = 80) -> dict[str, Any]:
    """The anytime curves of a tuner benchmark's runs, thinned for shipping: maze -> strategy ->
    ``evals`` / ``seconds`` -> :func:`curve_to_dict` (strategies with no evaluation left out)."""
    out: dict[str, Any] = {}
    for m in per_maze:
        row = out.setdefault(m["maze"], {})
        for s, rs in m["runs"].items():
            if not any(r["regret"] for r in rs):
                continue
            regret = [r["regret"] for r in rs]
            row[s] = {"evals": curve_to_dict(thin(regret_curve(regret), points)),
                      "seconds": curve_to_dict(thin(regret_curve(regret, [r["times"] for r in rs]), points))}
    return out


def regret_figure(curves: Mapping[str, Mapping[str, Any]], test: Sequence[str], ood: Sequence[str],
                  what: str = "evals") -> Figure:
    """Anytime curves of a tuner benchmark (:func:`benchmark_curves`), one panel per maze:
    best-so-far regret against evaluations (``what="evals"``) or seconds (``"seconds"``), median
    and quartiles over seeds."""
    xlabel = "evaluations" if what == "evals" else "seconds (overhead + planning)"
    names = list(test) + list(ood)
    cols = 4
    rows = -(-len(names) // cols)
    # panels small enough, and text large enough (9 pt and up), that the report's full-width display
    # (1,180 px for 2,100) keeps every label at 10 px or more
    fig = Figure(figsize=(3.5 * cols, 2.9 * rows), layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False).ravel()
    for ax, name in zip(axes, names):
        by_strategy = {s: curve_from_dict(c[what]) for s, c in curves[name].items()}
        plot_regret_curves(by_strategy, ax, xlabel, f"{name}{' (OOD)' if name in ood else ''}")
    for ax in axes[len(names):]:
        ax.set_visible(False)
    axes[0].legend(fontsize=9)
    return fig


def save_regret_figures(curves: Mapping[str, Mapping[str, Any]], folder: Path, test: Sequence[str],
                        ood: Sequence[str]) -> list[Path]:
    """Write ``tuner_regret_evals.png`` and ``tuner_regret_seconds.png`` (one panel per maze)."""
    written = []
    for what in ("evals", "seconds"):
        path = Path(folder) / f"tuner_regret_{what}.png"
        regret_figure(curves, test, ood, what).savefig(path, dpi=90)
        written.append(path)
    return written


def ecdf_panels(summary: Mapping[str, Any]) -> dict[str, dict[str, tuple[list[int], list[float]]]]:
    """The runtime ECDFs of a drawn-suite summary (:func:`~mazeplan.bench.tuner.summary.drawn_summary`):
    ``suite (stratum, mazes)`` -> strategy -> (evaluations, share of runs at the target).

    Example:
        >>> s = {"groups": {"test": {"all": {"mazes": 2, "strategies": {"random": {"ecdf": {"evals": [1, 10],
        ...      "share": [0.0, 0.5]}}}}}}}
        >>> ecdf_panels(s)
        {'test (all, 2 mazes)': {'random': ([1, 10], [0.0, 0.5])}}
    """
    out: dict[str, dict[str, tuple[list[int], list[float]]]] = {}
    for suite, strata in summary["groups"].items():
        for stratum, g in strata.items():
            if g.get("mazes"):
                out[f"{suite} ({stratum}, {g['mazes']} mazes)"] = {
                    s: (list(e["ecdf"]["evals"]), list(e["ecdf"]["share"])) for s, e in g["strategies"].items()}
    return out


def plot_ecdf(curves: Mapping[str, tuple[Sequence[int], Sequence[float]]], ax: Axes | None = None,
              title: str = "") -> Axes:
    """Draw one step line per strategy: share of (maze, seed) runs within the target by each
    number of evaluations (log x axis)."""
    if ax is None:
        ax = Figure().subplots()
    for i, (name, (x, y)) in enumerate(curves.items()):
        ax.step(x, y, where="post", label=name, color=STRATEGY_COLORS.get(name, "black" if name == "oracle" else None),
                linestyle=cast(Any, series_style(i)["linestyle"]))
    ax.set_xscale("log")
    ax.set_ylim(0, 1.02)
    ax.set_xlabel("evaluations")
    ax.set_ylabel("share of runs within 1 %")
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)
    return ax


def save_ecdf_figures(summary: Mapping[str, Any], path: Path) -> Path:
    """Write the runtime ECDF figure of a drawn-suite summary, one panel per suite and stratum."""
    panels = ecdf_panels(summary)
    cols = 2
    rows = max(1, -(-len(panels) // cols))
    fig = Figure(figsize=(5.5 * cols, 3.8 * rows), layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False).ravel()
    for ax, (title, curves) in zip(axes, panels.items()):
        plot_ecdf(curves, ax, title)
    for ax in axes[len(panels):]:
        ax.set_visible(False)
    axes[0].legend(fontsize=7)
    fig.savefig(path, dpi=90)
    return Path(path)
