"""Numbers that hold: a value over seeds or repeated runs as its median and range, and wall
times as the median of repeated runs."""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, TypeVar

T = TypeVar("T")


def fmt(x: float, digits: int = 3) -> str:
    """``x`` to ``digits`` significant digits (whole numbers from ``10**digits`` up).

    Example:
        >>> fmt(166.0), fmt(0.000442345), fmt(-12.5), fmt(1234.4)
        ('166', '0.000442', '-12.5', '1234')
    """
    if abs(x) >= 10**digits:
        return f"{x:.0f}"
    return f"{x:.{digits}g}"


def ratio(x: float, bound: str = "", digits: int = 3) -> str:
    """A ratio to ``digits`` significant figures (1,190x, never 1191x), after ``bound`` (">=" or "<=") when it is
    one; "-" when it is not finite.

    Example:
        >>> ratio(8.133), ratio(0.6114), ratio(1191.474), ratio(24.3, ">="), ratio(2456.0, digits=2)
        ('8.13x', '0.611x', '1,190x', '>= 24.3x', '2,500x')
    """
    if not math.isfinite(x):
        return "-"
    places = digits - 1 - math.floor(math.log10(abs(x))) if x else 0
    text = f"{round(x, places):,.0f}" if places <= 0 else f"{x:.{digits}g}"
    return (f"{bound} " if bound else "") + text + "x"


@dataclass(frozen=True)
class Spread:
    """Median, smallest and largest of ``n`` values (of seeds or of repeated runs).

    Example:
        >>> s = Spread.of([3, 1, 2, 8])
        >>> str(s), s.n
        ('2.5 [1-8]', 4)
        >>> str(Spread.of([7, 7, 7]))
        '7'
    """

    median: float
    low: float
    high: float
    n: int

    @classmethod
    def of(cls, values: Sequence[float]) -> Spread:
        """The spread of ``values`` (at least one)."""
        xs = [float(v) for v in values]
        return cls(statistics.median(xs), min(xs), max(xs), len(xs))

    def __str__(self) -> str:
        if self.low == self.high:
            return fmt(self.median)
        return f"{fmt(self.median)} [{fmt(self.low)}-{fmt(self.high)}]"

    def to_dict(self) -> dict[str, float]:
        """JSON-ready form."""
        return {"median": self.median, "min": self.low, "max": self.high, "n": self.n}


@dataclass(frozen=True)
class Timing:
    """Wall time of repeated runs, in seconds; printed in milliseconds with its range.

    Example:
        >>> str(Timing(Spread.of([0.00042, 0.00051, 0.0169])))
        '0.51 ms [0.42-16.9]'
    """

    seconds: Spread

    def __str__(self) -> str:
        s = self.seconds
        return f"{fmt(1e3 * s.median)} ms [{fmt(1e3 * s.low)}-{fmt(1e3 * s.high)}]"

    def to_dict(self) -> dict[str, float]:
        """JSON-ready form (seconds)."""
        return self.seconds.to_dict()


#: Fewest timed runs behind a time, whatever the budget.
MIN_REPEATS = 3


def timed(fn: Callable[[], T], repeats: int, budget: float = 0.5) -> tuple[T, Timing]:
    """Run ``fn`` once untimed (compilation, caches), then up to ``repeats`` times timed, stopping
    early once ``budget`` seconds are spent and at least :data:`MIN_REPEATS` runs are in.

    Returns:
        The last result and the :class:`Timing` of the timed runs.

    Example:
        >>> result, t = timed(lambda: sum(range(1000)), repeats=5)
        >>> result, t.seconds.n
        (499500, 5)
    """
    result = fn()
    times: list[float] = []
    while len(times) < repeats and (len(times) < MIN_REPEATS or sum(times) < budget):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return result, Timing(Spread.of(times))


def jsonable(x: Any) -> Any:
    """``x`` with every :class:`Spread` and :class:`Timing` inside replaced by its dict."""
    if isinstance(x, (Spread, Timing)):
        return x.to_dict()
    if isinstance(x, dict):
        return {k: jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [jsonable(v) for v in x]
    return x
