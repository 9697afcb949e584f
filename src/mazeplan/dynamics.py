"""Motion model: which moves exist and how a slippery cell deflects them."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from mazeplan.errors import MazeplanError
from mazeplan.frozen import FrozenDict
from mazeplan.terrain import Legend
from mazeplan.values import flag, weights

#: 4-connected moves (d_row, d_col) in action order: up, right, down, left.
MOVES_4 = ((-1, 0), (0, 1), (1, 0), (0, -1))
#: 8-connected moves in action order: clockwise from up.
MOVES_8 = ((-1, 0), (-1, 1), (0, 1), (1, 1), (1, 0), (1, -1), (0, -1), (-1, -1))


@dataclass(frozen=True)
class Dynamics:
    """How moves behave.

    Attributes:
        connectivity: 4 (straight moves) or 8 (also diagonals, which need both orthogonally
            adjacent cells passable: no corner cutting).
        slip: Probability, per terrain name, that a move started on that terrain goes astray.
            Terrain not named uses its own default slip; ``Dynamics.deterministic()`` sets all to 0.
        slip_model: ``"sideways"``: a slip goes to one of the two perpendicular directions, half
            each; ``"uniform"``: to each of the other directions with equal probability.
        deterministic_all: If true, every terrain's slip is 0 unless named in ``slip``.

    Example:
        >>> Dynamics(connectivity=8).moves[1]
        (-1, 1)
    """

    connectivity: int = 4
    slip: Mapping[str, float] = field(default_factory=dict)
    slip_model: str = "sideways"
    deterministic_all: bool = False

    def __post_init__(self) -> None:
        if not (isinstance(self.connectivity, (int, np.integer)) and not isinstance(self.connectivity, bool)
                and self.connectivity in (4, 8)):
            raise MazeplanError(f"connectivity must be 4 or 8, got {self.connectivity!r}")
        if not (isinstance(self.slip_model, str) and self.slip_model in ("sideways", "uniform")):
            raise MazeplanError(f"slip_model must be 'sideways' or 'uniform', got {self.slip_model!r}")
        flag("deterministic_all", self.deterministic_all)
        slip = weights("slip", self.slip)
        for name, p in slip.items():
            if not 0.0 <= p <= 1.0:
                raise MazeplanError(f"slip for {name!r} must be a probability in [0, 1], got {p}")
        object.__setattr__(self, "connectivity", int(self.connectivity))
        object.__setattr__(self, "deterministic_all", bool(self.deterministic_all))
        object.__setattr__(self, "slip", FrozenDict(slip))

    def __hash__(self) -> int:
        return hash((self.connectivity, tuple(sorted(self.slip.items())), self.slip_model, self.deterministic_all))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Dynamics) and (
            (self.connectivity, dict(self.slip), self.slip_model, self.deterministic_all)
            == (other.connectivity, dict(other.slip), other.slip_model, other.deterministic_all)
        )

    @classmethod
    def deterministic(cls, connectivity: int = 4) -> Dynamics:
        """Moves always go where intended."""
        return cls(connectivity=connectivity, deterministic_all=True)

    @property
    def moves(self) -> tuple[tuple[int, int], ...]:
        """(d_row, d_col) of each action, in action order."""
        return MOVES_4 if self.connectivity == 4 else MOVES_8

    @property
    def lengths(self) -> np.ndarray:
        """Length of each move: 1 straight, sqrt 2 diagonal.  # [A]"""
        return np.array([math.hypot(dr, dc) for dr, dc in self.moves])

    def slip_by_code(self, legend: Legend) -> np.ndarray:
        """Slip probability of each terrain code.  # [T]"""
        for name in self.slip:
            legend.code(name)
        default = [0.0 if self.deterministic_all else t.slip for t in legend.terrains]
        return np.array([self.slip.get(t.name, d) for t, d in zip(legend.terrains, default)])

    def outcome_table(self) -> np.ndarray:
        """Deflection weights: ``table[a, b]`` is the share of the slip probability that sends
        action ``a`` in direction ``b`` (rows sum to 1, zero on the diagonal).  # [A, A]"""
        n = self.connectivity
        table = np.zeros((n, n))
        for a in range(n):
            if self.slip_model == "uniform":
                table[a] = 1.0 / (n - 1)
                table[a, a] = 0.0
            else:
                quarter = n // 4  # 90 degrees, in action steps
                table[a, (a + quarter) % n] = 0.5
                table[a, (a - quarter) % n] = 0.5
        return table
