"""The tuner benchmark's figures in the field's forms: bootstrap intervals on geometric means,
COCO's average runtime (aRT), runtime ECDFs and normalised regret at a budget."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

#: Budgets (evaluations) at which regret and hit rates are reported.
BUDGETS = (8, 16, 32, 64)


def geomean_interval(ratios: Sequence[float], level: float = 0.9, resamples: int = 2000,
                     seed: int = 0) -> dict[str, float]:
    """Geometric mean of ``ratios`` with a percentile bootstrap interval (the ratios resampled with
    replacement, ``resamples`` times, ``numpy`` seed ``seed``).

    Example:
        >>> g = geomean_interval([2.0, 2.0, 2.0])
        >>> g["geomean"], g["low"], g["high"]
        (2.0, 2.0, 2.0)
    """
    logs = np.log(np.asarray(ratios, float))
    rng = np.random.default_rng(seed)
    means = logs[rng.integers(len(logs), size=(resamples, len(logs)))].mean(axis=1)
    lo, hi = np.percentile(means, [50 * (1 - level), 50 * (1 + level)])
    return {"geomean": round(math.exp(float(logs.mean())), 3), "low": round(math.exp(float(lo)), 3),
            "high": round(math.exp(float(hi)), 3)}


def art(evals: Sequence[int | None], caps: Sequence[int] | int) -> float:
    """COCO's average runtime: the evaluations of every run (a run that missed the target counted
    with its cap) over the number of runs that hit it; ``inf`` when none did.

    Example:
        >>> art([10, None, 30], 100)  # (10 + 100 + 30) / 2
        70.0
    """
    caps = [caps] * len(evals) if isinstance(caps, int) else list(caps)
    hits = sum(e is not None for e in evals)
    total = sum(c if e is None else e for e, c in zip(evals, caps))
    return math.inf if hits == 0 else total / hits


def ecdf(evals: Sequence[int | None], grid: Sequence[int]) -> list[float]:
    """Share of runs at the target by each evaluation count of ``grid`` (missed runs never count).

    Example:
        >>> ecdf([1, 4, None, 9], [1, 4, 10])
        [0.25, 0.5, 0.75]
    """
    hit = np.array([math.inf if e is None else e for e in evals], float)
    return [round(float((hit <= g).mean()), 4) for g in grid]


def regret_at(trace: Sequence[float], budget: int) -> float:
    """Best-so-far regret after ``budget`` evaluations of a run's regret ``trace``; a run that
    stopped earlier (it found the exact best) has regret 0 from then on.

    Example:
        >>> regret_at([1.0, 0.5, 0.0], 8), regret_at([1.0, 0.5, 0.2], 2)
        (0.0, 0.5)
    """
    if budget <= len(trace):
        return float(trace[budget - 1])
    return 0.0 if not trace or trace[-1] == 0.0 else float(trace[-1])


def log_grid(top: int, points: int = 40) -> list[int]:
    """Evaluation counts 1..``top`` spaced evenly on a log scale (no repeats).

    Example:
        >>> log_grid(100, 5)
        [1, 3, 10, 32, 100]
    """
    return sorted({int(round(x)) for x in np.logspace(0, math.log10(max(top, 1)), points)})
