"""Reward design: what the planner earns for each move."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from mazeplan.errors import MazeplanError
from mazeplan.frozen import FrozenDict
from mazeplan.terrain import Legend
from mazeplan.values import real, weights


@dataclass(frozen=True)
class RewardPolicy:
    """The planner's reward weights. Only their ratios matter to the optimal policy.

    Attributes:
        step: Reward per unit of move length (a straight move has length 1, a diagonal sqrt 2).
        goal: Reward on entering the goal (earned with the step reward of that move).
        wall_bump: Reward for a move into a wall or off the map (the robot stays in place).
        penalty: Reward on entering a cell of the named terrain; terrain not named here uses
            its own default penalty (see :class:`~mazeplan.terrain.Terrain`).
        name: A label for tables and plots.

    Example:
        >>> RewardPolicy.low_penalty().penalty["speed_bump"]
        -2.0
    """

    step: float = -1.0
    goal: float = 200.0
    wall_bump: float = -1.0
    penalty: Mapping[str, float] = field(default_factory=dict)
    name: str = "custom"

    def __post_init__(self) -> None:
        for what in ("step", "goal", "wall_bump"):
            object.__setattr__(self, what, real(f"reward {what}", getattr(self, what)))
        object.__setattr__(self, "penalty", FrozenDict(weights("penalty", self.penalty)))

    def __hash__(self) -> int:
        return hash((self.step, self.goal, self.wall_bump, tuple(sorted(self.penalty.items()))))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, RewardPolicy) and (
            (self.step, self.goal, self.wall_bump, dict(self.penalty))
            == (other.step, other.goal, other.wall_bump, dict(other.penalty))
        )

    @classmethod
    def low_penalty(cls) -> RewardPolicy:
        """Low penalties, the paper's first policy: obstacles cost little, so short paths win.

        The paper gives no weights; these are mazeplan's.
        """
        return cls(step=-1.0, goal=200.0, wall_bump=-1.0,
                   penalty={"speed_bump": -2.0, "oil": -1.0}, name="low_penalty")

    @classmethod
    def high_penalty(cls) -> RewardPolicy:
        """High penalties, the paper's second policy: obstacles cost much, so detours win.

        The paper gives no weights; these are mazeplan's.
        """
        return cls(step=-1.0, goal=200.0, wall_bump=-1.0,
                   penalty={"speed_bump": -10.0, "oil": -5.0}, name="high_penalty")

    @classmethod
    def preset(cls, name: str) -> RewardPolicy:
        """A preset by name: ``low_penalty`` or ``high_penalty``."""
        presets = {"low_penalty": cls.low_penalty, "high_penalty": cls.high_penalty}
        if name not in presets:
            raise MazeplanError(f"unknown reward preset {name!r}; known: {', '.join(presets)}")
        return presets[name]()

    def entry_rewards(self, legend: Legend) -> list[float]:
        """Reward on entering each terrain code of ``legend`` (unknown names are an error)."""
        for name in self.penalty:
            legend.code(name)
        return [float(self.penalty.get(t.name, t.penalty)) for t in legend.terrains]
