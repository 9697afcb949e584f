"""DesignSpace: the planner's knobs, with levels or ranges, and how a point becomes a Design.

Knob names: ``step``, ``goal``, ``wall_bump`` (the planner's rewards), ``penalty.<terrain>``
(reward on entering that terrain), ``gamma``, ``theta`` (policy-evaluation threshold) and
``slip.<terrain>`` (the slip the planner *assumes* on that terrain; the planner is otherwise
deterministic). A knob left out of the space keeps its default value (:data:`KNOB_DEFAULTS`).

The default space (:func:`default_space`) has 10,800 points: goal reward in {10, 100, 1000},
wall bump in {-1, -5, -20}, speed-bump penalty in {0, -1, -2, -3, -5, -8, -12, -20, -35, -60},
oil penalty in {0, -2, -5, -10, -25}, gamma in {0.5, 0.8, 0.9, 0.95, 0.98, 0.99, 0.995, 0.999},
assumed oil slip in {0, 0.2, 0.4}, step -1 (theta keeps its default: the fast planner evaluates
policies exactly). A user who does not know the true costs searches a wide range of each knob, so
on a maze where terrain forces trade-offs only a few points in a thousand are within 1 % of the best.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from mazeplan.dynamics import Dynamics
from mazeplan.errors import MazeplanError
from mazeplan.rewards import RewardPolicy
from mazeplan.terrain import Legend
from mazeplan.tune.scenario import Design

#: Value of a knob that the space leaves out.
KNOB_DEFAULTS: dict[str, float] = {"step": -1.0, "goal": 200.0, "wall_bump": -1.0, "gamma": 0.95, "theta": 1e-4}
_PLAIN = ("step", "goal", "wall_bump", "gamma", "theta")

Point = dict[str, float]


def _transform(name: str, value: float) -> float:
    """The knob on the scale it varies on: log for theta and goal, -log10(1 - gamma), symlog for rewards."""
    if name == "theta":
        return math.log10(value)
    if name == "gamma":
        return -math.log10(max(1.0 - value, 1e-4))
    if name.startswith("slip."):
        return value
    return math.copysign(math.log1p(abs(value)), value)


def _transform_array(name: str, values: np.ndarray) -> np.ndarray:
    """:func:`_transform` of many values of one knob at once.  # [N]"""
    if name == "theta":
        return np.log10(values)
    if name == "gamma":
        return -np.log10(np.maximum(1.0 - values, 1e-4))
    if name.startswith("slip."):
        return values.astype(np.float64)
    return np.copysign(np.log1p(np.abs(values)), values)


@dataclass(frozen=True)
class Knob:
    """One design knob: discrete ``levels`` or a continuous range ``[low, high]``.

    Attributes:
        name: ``step``, ``goal``, ``wall_bump``, ``gamma``, ``theta``, ``penalty.<terrain>`` or ``slip.<terrain>``.
        levels: Allowed values in order (discrete knob), or empty.
        low: Lower end of a continuous knob.
        high: Upper end of a continuous knob.
        log: Sample a continuous knob on a log scale (both ends of one sign, non-zero).
    """

    name: str
    levels: tuple[float, ...] = ()
    low: float | None = None
    high: float | None = None
    log: bool = False

    def __post_init__(self) -> None:
        kind, _, terrain = self.name.partition(".")
        if not ((self.name in _PLAIN) or (kind in ("penalty", "slip") and terrain)):
            raise MazeplanError(f"unknown knob {self.name!r}; expected one of {', '.join(_PLAIN)}, "
                                "penalty.<terrain> or slip.<terrain>")
        object.__setattr__(self, "levels", tuple(float(v) for v in self.levels))
        if self.levels:
            if self.low is not None or self.high is not None:
                raise MazeplanError(f"knob {self.name!r}: give levels or a range, not both")
            if len(set(self.levels)) != len(self.levels):
                raise MazeplanError(f"knob {self.name!r}: levels repeat: {list(self.levels)}")
            values: Sequence[float] = self.levels
        else:
            if self.low is None or self.high is None:
                raise MazeplanError(f"knob {self.name!r}: needs levels or both low and high")
            if not self.low < self.high:
                raise MazeplanError(f"knob {self.name!r}: low {self.low} must be below high {self.high}")
            if self.log and not (self.low * self.high > 0):
                raise MazeplanError(f"knob {self.name!r}: a log range needs both ends non-zero and of one sign")
            values = (self.low, self.high)
        for v in values:
            self.check_value(v)

    def check_value(self, v: float) -> None:
        """A clear error if ``v`` is not a valid value of this knob."""
        if not math.isfinite(v):
            raise MazeplanError(f"knob {self.name!r}: values must be finite, got {v}")
        if self.name == "gamma" and not 0.0 < v <= 1.0:
            raise MazeplanError(f"knob 'gamma': values must be in (0, 1], got {v}")
        if self.name == "theta" and not v > 0:
            raise MazeplanError(f"knob 'theta': values must be positive, got {v}")
        if self.name.startswith("slip.") and not 0.0 <= v <= 1.0:
            raise MazeplanError(f"knob {self.name!r}: values must be probabilities in [0, 1], got {v}")

    @property
    def discrete(self) -> bool:
        """Whether the knob has levels."""
        return bool(self.levels)

    def bounds(self) -> tuple[float, float]:
        """Transformed (low, high) used to scale the knob to [0, 1] for the ranker."""
        vals = [_transform(self.name, v) for v in (self.levels or (self.low, self.high))]  # type: ignore[arg-type]
        return min(vals), max(vals)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        if self.levels:
            return {"name": self.name, "levels": list(self.levels)}
        return {"name": self.name, "low": self.low, "high": self.high, "log": self.log}


class DesignSpace:
    """An ordered set of knobs.

    Example:
        >>> space = DesignSpace([Knob("gamma", (0.9, 0.99)), Knob("penalty.oil", (0.0, -5.0))])
        >>> space.size, space.point_at(3)
        (4, {'gamma': 0.99, 'penalty.oil': -5.0})
        >>> space.to_design(space.point_at(3)).rewards.penalty["oil"]
        -5.0
    """

    def __init__(self, knobs: Sequence[Knob]):
        self.knobs: tuple[Knob, ...] = tuple(knobs)
        if not self.knobs:
            raise MazeplanError("the design space is empty: give at least one knob")
        names = [k.name for k in self.knobs]
        if len(set(names)) != len(names):
            raise MazeplanError(f"the design space names a knob twice: {names}")
        self.names: tuple[str, ...] = tuple(names)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, DesignSpace) and self.knobs == other.knobs

    def __hash__(self) -> int:
        return hash(self.knobs)

    def __repr__(self) -> str:
        return f"DesignSpace({list(self.knobs)!r})"

    @property
    def discrete(self) -> bool:
        """Whether every knob has levels (the space can be enumerated)."""
        return all(k.discrete for k in self.knobs)

    @property
    def size(self) -> int:
        """Number of points (only for a discrete space)."""
        if not self.discrete:
            raise MazeplanError("a space with continuous knobs has no finite size")
        return math.prod(len(k.levels) for k in self.knobs)

    def check_legend(self, legend: Legend) -> None:
        """A clear error if a knob names a terrain the maze does not have, or one it never enters (impassable:
        the knob would change nothing, as ``solve`` refuses ``--penalty`` and ``--slip`` on it)."""
        for k in self.knobs:
            kind, _, terrain = k.name.partition(".")
            if kind in ("penalty", "slip") and terrain not in legend.names:
                raise MazeplanError(f"knob {k.name!r}: unknown terrain {terrain!r}; known: {', '.join(legend.names)}")
            if kind in ("penalty", "slip") and not legend[legend.code(terrain)].passable:
                raise MazeplanError(f"knob {k.name!r}: {terrain} is impassable in this maze, so it is never entered "
                                    "and the knob would tune nothing; tune a design space without it (DesignSpace "
                                    "in Python), or declare the terrain passable")

    def point_at(self, index: int) -> Point:
        """The ``index``-th point of the grid, in row-major (last knob fastest) order."""
        if not 0 <= index < self.size:
            raise MazeplanError(f"point index {index} outside the space of {self.size} points")
        point: Point = {}
        for k in reversed(self.knobs):
            index, i = divmod(index, len(k.levels))
            point[k.name] = k.levels[i]
        return {name: point[name] for name in self.names}

    def index_of(self, point: Mapping[str, float]) -> int:
        """Inverse of :meth:`point_at`."""
        index = 0
        for k in self.knobs:
            try:
                i = k.levels.index(float(point[k.name]))
            except (KeyError, ValueError):
                raise MazeplanError(f"{point.get(k.name)!r} is not a level of knob {k.name!r}") from None
            index = index * len(k.levels) + i
        return index

    def points(self) -> Iterator[Point]:
        """Every point, in :meth:`point_at` order."""
        for values in itertools.product(*(k.levels for k in self.knobs)):
            yield dict(zip(self.names, values))

    def sample(self, rng: np.random.Generator) -> Point:
        """One random point (levels uniformly; ranges uniformly, or log-uniformly)."""
        point: Point = {}
        for k in self.knobs:
            if k.discrete:
                point[k.name] = k.levels[int(rng.integers(len(k.levels)))]
            elif k.log:
                lo, hi = sorted((math.log(abs(k.low)), math.log(abs(k.high))))  # type: ignore[arg-type]
                point[k.name] = math.copysign(math.exp(rng.uniform(lo, hi)), k.low)  # type: ignore[arg-type]
            else:
                point[k.name] = float(rng.uniform(float(k.low or 0.0), float(k.high or 0.0)))
        return point

    def check_point(self, point: Mapping[str, float]) -> Point:
        """The point with float values, or a clear error."""
        missing = set(self.names) - set(point)
        extra = set(point) - set(self.names)
        if missing or extra:
            raise MazeplanError(f"design point knobs {sorted(point)} do not match the space {list(self.names)}")
        out: Point = {}
        for k in self.knobs:
            v = float(point[k.name])
            k.check_value(v)
            out[k.name] = v
        return out

    def key(self, point: Mapping[str, float]) -> str:
        """A canonical string of the point (the cache key)."""
        return ";".join(f"{n}={float(point[n])!r}" for n in self.names)

    def encode(self, point: Mapping[str, float]) -> np.ndarray:
        """The point scaled to [0, 1] per knob on its natural scale.  # [K]"""
        out = np.empty(len(self.knobs))
        for i, k in enumerate(self.knobs):
            lo, hi = k.bounds()
            v = _transform(k.name, float(point[k.name]))
            out[i] = 0.5 if hi == lo else (v - lo) / (hi - lo)
        return out

    def encode_many(self, points: Sequence[Mapping[str, float]]) -> np.ndarray:
        """:meth:`encode` of many points at once.  # [N, K]"""
        return self.encode_values(self.values(points))

    def values(self, points: Sequence[Mapping[str, float]]) -> np.ndarray:
        """The knob values of ``points`` as columns in :attr:`names` order.  # [N, K]"""
        rows = [[float(p[n]) for n in self.names] for p in points]
        return np.array(rows, dtype=np.float64).reshape(-1, len(self.names))

    def grid_values(self) -> np.ndarray:
        """The knob values of every point, in :meth:`point_at` order (a discrete space).  # [N, K]

        Example:
            >>> DesignSpace([Knob("gamma", (0.9, 0.99)), Knob("goal", (1.0, 2.0))]).grid_values().tolist()
            [[0.9, 1.0], [0.9, 2.0], [0.99, 1.0], [0.99, 2.0]]
        """
        shape = tuple(len(k.levels) for k in self.knobs)
        if not self.discrete:
            raise MazeplanError("a space with continuous knobs has no grid of points")
        index = np.indices(shape).reshape(len(shape), -1)
        return np.stack([np.asarray(k.levels)[i] for k, i in zip(self.knobs, index)], axis=1)

    def encode_values(self, values: np.ndarray) -> np.ndarray:
        """:meth:`encode` of knob-value rows (:meth:`values`).  # [N, K]"""
        out = np.empty(values.shape)
        for i, k in enumerate(self.knobs):
            lo, hi = k.bounds()
            out[:, i] = 0.5 if hi == lo else (_transform_array(k.name, values[:, i]) - lo) / (hi - lo)
        return out

    def knob_column(self, values: np.ndarray, name: str, default: float) -> np.ndarray:
        """The column of knob ``name`` in ``values`` rows, or ``default`` where the space leaves it out.  # [N]"""
        if name in self.names:
            return values[:, self.names.index(name)]
        return np.full(values.shape[0], KNOB_DEFAULTS.get(name, default))

    def to_design(self, point: Mapping[str, float]) -> Design:
        """The planner inputs of a point; knobs not in the space keep :data:`KNOB_DEFAULTS`."""
        p = self.check_point(point)
        plain = {**KNOB_DEFAULTS, **{n: v for n, v in p.items() if n in _PLAIN}}
        penalty = {n.split(".", 1)[1]: v for n, v in p.items() if n.startswith("penalty.")}
        slip = {n.split(".", 1)[1]: v for n, v in p.items() if n.startswith("slip.")}
        rewards = RewardPolicy(step=plain["step"], goal=plain["goal"], wall_bump=plain["wall_bump"], penalty=penalty,
                               name="design")
        return Design(rewards, plain["gamma"], plain["theta"], Dynamics(slip=slip, deterministic_all=True))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {"knobs": [k.to_dict() for k in self.knobs]}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> DesignSpace:
        """Inverse of :meth:`to_dict`."""
        try:
            return cls([Knob(**({**k, "levels": tuple(k.get("levels", ()))})) for k in data["knobs"]])
        except (KeyError, TypeError) as err:
            raise MazeplanError(f"not a design space: {err}") from None


def default_space() -> DesignSpace:
    """The default discrete space (10,800 points; see the module docstring)."""
    return DesignSpace([
        Knob("goal", (10.0, 100.0, 1000.0)),
        Knob("wall_bump", (-1.0, -5.0, -20.0)),
        Knob("penalty.speed_bump", (0.0, -1.0, -2.0, -3.0, -5.0, -8.0, -12.0, -20.0, -35.0, -60.0)),
        Knob("penalty.oil", (0.0, -2.0, -5.0, -10.0, -25.0)),
        Knob("gamma", (0.5, 0.8, 0.9, 0.95, 0.98, 0.99, 0.995, 0.999)),
        Knob("slip.oil", (0.0, 0.2, 0.4)),
    ])
