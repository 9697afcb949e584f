"""Outcome: what a design point achieved in the true world, and the partial order on outcomes.

Outcomes are ordered (:func:`compare`): higher success probability first (a difference of at
most ``1e-3`` is no difference), then higher expected true return, then lower planning cost
(sweeps). The order is partial: ties and two failures are incomparable.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from typing import Any

from mazeplan.errors import MazeplanError

#: Success probabilities closer than this are equal.
SUCCESS_TOL = 1e-3
#: Relative tolerance below which two expected returns are equal.
RETURN_RTOL = 1e-9
#: Success probability at or below which a design point has failed.
FAILURE_LEVEL = SUCCESS_TOL


@dataclass(frozen=True)
class Outcome:
    """What a design point achieved in the true world.

    Attributes:
        success_probability: Probability of reaching the goal within the horizon.
        expected_true_return: Expected reference reward accumulated within the horizon (undiscounted).
        expected_steps: Expected moves until the goal or the horizon.
        terrain_hits: Expected cells entered, by terrain name (free not counted).
        path_steps: Moves of the planner's path in its own model (:func:`~mazeplan.rollout.traced_path`: the
            intended moves, or the most likely trajectory where only slips carry the policy to the goal).
        reached: Whether that path reaches the goal.
        iterations: Policy-iteration improvement steps of the planner.
        sweeps: Bellman sweeps (or exact evaluations) of the planner.
        seconds: Planning wall time (a batched solve's time shared equally by its points).
        converged: Whether the planner's solver converged.
    """

    success_probability: float
    expected_true_return: float
    expected_steps: float
    terrain_hits: Mapping[str, float]
    path_steps: int
    reached: bool
    iterations: int
    sweeps: int
    seconds: float
    converged: bool = True

    @property
    def expected_true_cost(self) -> float:
        """Minus the expected true return."""
        return -self.expected_true_return

    @property
    def failed(self) -> bool:
        """Whether the goal is (almost) never reached."""
        return self.success_probability <= FAILURE_LEVEL

    def loss(self) -> float:
        """A scalar consistent with :func:`compare` for scalar optimisers (lower is better)."""
        return (1.0 - self.success_probability) * 1e5 + self.expected_true_cost + 1e-6 * self.sweeps

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready fields, with ``expected_true_cost`` added."""
        d = asdict(self)
        d["terrain_hits"] = dict(self.terrain_hits)
        d["expected_true_cost"] = self.expected_true_cost
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Outcome:
        """Inverse of :meth:`to_dict`."""
        names = ("success_probability", "expected_true_return", "expected_steps", "terrain_hits", "path_steps",
                 "reached", "iterations", "sweeps", "seconds", "converged")
        try:
            return cls(**{k: d[k] for k in names if k in d})
        except TypeError as err:
            raise MazeplanError(f"not an outcome record: {err}") from None


def compare(a: Outcome, b: Outcome) -> int | None:
    """1 if ``a`` is better, -1 if ``b`` is, None if they are incomparable (a tie, or two failures).

    Example:
        >>> o = Outcome(1.0, -40.0, 40.0, {}, 40, True, 5, 100, 0.01)
        >>> compare(o, Outcome(1.0, -50.0, 50.0, {}, 50, True, 5, 100, 0.01))
        1
    """
    if a.failed and b.failed:
        return None
    if abs(a.success_probability - b.success_probability) > SUCCESS_TOL:
        return 1 if a.success_probability > b.success_probability else -1
    scale = max(1.0, abs(a.expected_true_return), abs(b.expected_true_return))
    if abs(a.expected_true_return - b.expected_true_return) > RETURN_RTOL * scale:
        return 1 if a.expected_true_return > b.expected_true_return else -1
    if a.sweeps != b.sweeps:
        return 1 if a.sweeps < b.sweeps else -1
    return None


def sort_key(o: Outcome) -> tuple[float, float, float]:
    """A total order refining :func:`compare` (ascending is better first): for sorting and Kendall tau."""
    bucket = math.floor(o.success_probability / SUCCESS_TOL + 1e-9) if not o.failed else -1
    return (-bucket, o.expected_true_cost, o.sweeps)


def best_outcome(outcomes: list[Outcome]) -> Outcome:
    """The best outcome: highest success probability, then within ``1e-3`` of it the lowest true cost."""
    if not outcomes:
        raise MazeplanError("no outcomes to choose the best from")
    top = max(o.success_probability for o in outcomes)
    near = [o for o in outcomes if o.success_probability >= top - SUCCESS_TOL]
    return min(near, key=lambda o: (o.expected_true_cost, o.sweeps))


def within(o: Outcome, best: Outcome, eps: float) -> bool:
    """Whether ``o`` is within ``eps`` of ``best``: success probability within ``1e-3`` and
    expected true cost at most ``(1 + eps)`` times the best's (``eps = 0``: as good as the best)."""
    if o.success_probability < best.success_probability - SUCCESS_TOL:
        return False
    slack = eps * abs(best.expected_true_cost) + RETURN_RTOL * max(1.0, abs(best.expected_true_cost))
    return o.expected_true_cost <= best.expected_true_cost + slack
