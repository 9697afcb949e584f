"""Spider (radar) plot of the top design points: accumulated true reward of R0..R11 per maze,
as in the paper's Figure (top-12 reward policies on 8 mazes at low and high gamma)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator


@dataclass(frozen=True)
class RadarData:
    """Spokes and one closed polygon per series.

    Attributes:
        labels: Spoke labels (R0, R1, ...).  # [n]
        angles: Spoke angles in radians, closed (first repeated).  # [n + 1]
        series: Series name -> values, closed.  # [n + 1] each
    """

    labels: tuple[str, ...]
    angles: np.ndarray
    series: dict[str, np.ndarray]


def radar_data(labels: Sequence[str], series: Mapping[str, Sequence[float]]) -> RadarData:
    """Close each polygon and place the spokes evenly, starting at the top, clockwise.

    Example:
        >>> d = radar_data(["R0", "R1", "R2", "R3"], {"maze": [1, 2, 3, 4]})
        >>> d.series["maze"].tolist(), d.angles.round(3).tolist()
        ([1.0, 2.0, 3.0, 4.0, 1.0], [0.0, 1.571, 3.142, 4.712, 0.0])
    """
    n = len(labels)
    for name, v in series.items():
        if len(v) != n:
            raise ValueError(f"series {name!r} has {len(v)} values for {n} spokes")
    angles = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    closed = {k: np.r_[np.asarray(v, float), float(v[0])] for k, v in series.items()}
    return RadarData(tuple(labels), np.r_[angles, angles[:1]], closed)


def fmt(x: float) -> str:
    """A radius label: 4 significant digits, no trailing zeros."""
    return f"{x:.4g}"


#: Angle (radians) between the clipped marks of neighbouring series on one spoke.
CLIPPED_OFFSET = 0.16
#: Line style and marker of each series in turn: apart by shape as well as colour, so that a
#: polygon lying on another still shows.
SERIES_STYLES: tuple[tuple[str, str, str], ...] = (("#1f77b4", "--", "o"), ("#d62728", "-", "s"),
                                                  ("#2ca02c", ":", "^"), ("#9467bd", "-.", "D"))


def plot_radar(data: RadarData, ax: Axes | None = None, title: str = "",
               limits: tuple[float, float] | None = None, legend: bool = True,
               failed: Mapping[str, Sequence[bool]] | None = None, unit: str = "") -> Axes:
    """Draw the polygons on polar axes (created if ``ax`` is None), the radius spanning ``limits``
    (default: the range of the values not marked ``failed``, with a margin, so negative values plot too).

    A point marked in ``failed`` (series -> one flag per spoke) is drawn as an X on an inner ring
    (the lower limit), whatever its value, so a failure never sits among the good values. A value below
    given ``limits`` is clipped to the lower limit and marked (a triangle, its value beside). The radius
    labels (with ``unit``) stand between the first two spokes, clear of the spoke labels.

    Example:
        >>> d = radar_data(["R0", "R1", "R2"], {"low": [5, 7, -1]})
        >>> ax = plot_radar(d, failed={"low": [False, False, True]})
        >>> [round(float(x), 1) for x in ax.get_ylim()], ax.lines[-1].get_ydata().tolist()
        ([4.8, 7.2], [4.8])
    """
    if ax is None:
        ax = Figure(figsize=(4.5, 4.5)).add_subplot(projection="polar")
    ax.set_theta_offset(np.pi / 2)  # type: ignore[attr-defined]
    ax.set_theta_direction(-1)  # type: ignore[attr-defined]
    n = len(data.labels)
    flags = {k: np.r_[np.asarray(failed[k], bool), bool(failed[k][0])] if failed and k in failed
             else np.zeros(n + 1, bool) for k in data.series}
    if limits is None and data.series:
        good = [v[~flags[k]] for k, v in data.series.items() if (~flags[k]).any()]
        values = np.concatenate(good or list(data.series.values()))
        lo, hi = float(values.min()), float(values.max())
        pad = 0.1 * (hi - lo) or 1.0
        limits = (lo - pad, hi + pad)
    clipped_label = f"below {fmt(limits[0])}{unit}: clipped to the ring, value inside" if limits else ""
    span = limits[1] - limits[0] if limits is not None else 0.0
    inner = clipped = False
    for k, (name, values) in enumerate(data.series.items()):
        color, style, marker = SERIES_STYLES[k % len(SERIES_STYLES)]
        shown = np.where(flags[name], limits[0], values) if limits is not None else values
        if limits is not None:
            low = ~flags[name] & (values < limits[0])
            shown = np.where(low, limits[0], shown)
            # each series' clipped marks a little apart along the ring (so one never hides another), each value
            # just inside its own mark
            at = CLIPPED_OFFSET * (k - (len(data.series) - 1) / 2)
            for i in np.flatnonzero(low[:-1]):
                ax.plot(data.angles[i] + at, limits[0], ls="none", marker="v", ms=10, mec="black", color=color,
                        label=clipped_label, clip_on=False, zorder=5)
                ax.text(data.angles[i] + at, limits[0] - 0.16 * span, f"{values[i]:.2g}", fontsize=9,
                        color=color, ha="center", va="center", clip_on=False)
                clipped_label = "_nolegend_"
            inner = inner or bool(low.any() or flags[name].any())
            clipped = clipped or bool(low.any())
        ax.plot(data.angles, shown, lw=1.8, ls=style, marker=marker, ms=5, color=color, label=name)
        ax.fill(data.angles, shown, alpha=0.04, color=color)
    if limits is not None:
        ax.set_ylim(*limits)
        if inner:  # an inner ring to put the failures and the clipped values on (inside it, one circle of
            # values per series), apart by spoke
            ax.set_rorigin(limits[0] - (0.75 if clipped else 0.3) * span)  # type: ignore[attr-defined]
        label = "never arrives in time (on the inner ring)"
        for k, f in enumerate(flags.values()):
            if f[:-1].any():
                ax.plot(data.angles[:-1][f[:-1]], np.full(int(f[:-1].sum()), limits[0]), ls="none", marker="X",
                        ms=11, mec="black", color=SERIES_STYLES[k % len(SERIES_STYLES)][0], label=label,
                        clip_on=False, zorder=5)
                label = "_nolegend_"
    ax.set_xticks(data.angles[:-1])
    ax.set_xticklabels(data.labels, fontsize=12)
    lo, hi = ax.get_ylim()
    ticks = [t for t in MaxNLocator(4, steps=[1, 2, 2.5, 5, 10]).tick_values(lo, hi) if lo <= t <= hi]
    ax.set_yticks(ticks, [f"{fmt(t)}{unit}" for t in ticks])
    ax.set_rlabel_position(180.0 / max(n, 1))  # type: ignore[attr-defined]
    ax.tick_params(axis="y", labelsize=11, labelcolor="#222")
    for t in ax.get_yticklabels():  # readable where a data line crosses them
        t.set_bbox({"boxstyle": "round,pad=0.1", "fc": "white", "ec": "none", "alpha": 0.85})
    if title:
        ax.set_title(title, fontsize=12)
    if legend and data.series:
        ax.legend(fontsize=10, loc="upper right", bbox_to_anchor=(1.3, 1.1))
    return ax
