"""The benchmark's mazes and cases (seeded, built directly from numpy so they never change)."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from mazeplan.dynamics import Dynamics
from mazeplan.maze import Maze
from mazeplan.mdp.grid import GridMDP
from mazeplan.rewards import RewardPolicy


def random_maze(size: int, wall_fraction: float = 0.25, oil_fraction: float = 0.0, seed: int = 0) -> Maze:
    """A size x size grid with random walls (and oil), start at the top left, goal at the bottom right.

    Where walls cut the goal off from the start (1024 x 1024 at seed 0), the cells around both are
    opened; other mazes are left as drawn.

    Example:
        >>> random_maze(8).shape
        (8, 8)
    """
    rng = np.random.default_rng(seed)
    u = rng.random((size, size))
    terrain = np.zeros((size, size), dtype=np.int8)
    terrain[u < wall_fraction] = 1
    terrain[(u >= wall_fraction) & (u < wall_fraction + oil_fraction)] = 3
    terrain[0, 0] = terrain[-1, -1] = 0
    if not _connected(terrain != 1):  # walls around the start or the goal: open their 3 x 3 neighbourhoods
        terrain[:2, :2] = np.where(terrain[:2, :2] == 1, 0, terrain[:2, :2])
        terrain[-2:, -2:] = np.where(terrain[-2:, -2:] == 1, 0, terrain[-2:, -2:])
    return Maze(terrain, (0, 0), (size - 1, size - 1), name=f"random{size}")


def _connected(free: np.ndarray) -> bool:
    """Whether the top-left and bottom-right cells are 4-connected through non-wall cells."""
    from scipy.ndimage import label

    labels, _ = label(free)
    return bool(labels[0, 0] == labels[-1, -1] != 0)


@dataclass(frozen=True)
class Case:
    """One benchmark problem.

    Attributes:
        size: Side of the square grid.
        kind: ``"det"`` (deterministic), ``"slip"`` (slip on every free cell) or ``"oil"``
            (10% oil cells with slip, the rest deterministic).
        gamma: Discount.
        tol: Tolerance of every solver.
        slip: Slip probability where there is slip.
        cost: The plain expected-cost formulation (step -1, no goal bonus, no wall or oil
            cost) instead of the paper-style rewards (goal +200, wall bump -1, oil -5).
        seed: The random maze's seed (0 for every suite's case; others draw held-out mazes by the same rule).
    """

    size: int
    kind: str
    gamma: float
    tol: float
    slip: float = 0.1
    cost: bool = False
    seed: int = 0

    @property
    def label(self) -> str:
        """Short name, e.g. ``512-slip-g0.99``, ``512-cost-oil-g1`` or (another seed) ``512-det-g1-seed3``."""
        seed = f"-seed{self.seed}" if self.seed else ""
        return f"{self.size}-{'cost-' if self.cost else ''}{self.kind}-g{self.gamma:g}{seed}"

    def maze(self) -> Maze:
        """The maze."""
        return random_maze(self.size, oil_fraction=0.1 if self.kind == "oil" else 0.0, seed=self.seed)

    def rewards(self) -> RewardPolicy:
        """Step -1 per move; paper-style: goal +200, wall bump -1, oil -5; expected cost: nothing else."""
        if self.cost:
            return RewardPolicy(step=-1.0, goal=0.0, wall_bump=0.0, penalty={"oil": 0.0}, name="expected_cost")
        return RewardPolicy()

    def mdp(self) -> GridMDP:
        """The grid MDP of the case."""
        slip = {"free": self.slip} if self.kind == "slip" else {"oil": self.slip} if self.kind == "oil" else {}
        return GridMDP(self.maze(), self.rewards(), Dynamics(slip=slip, deterministic_all=True), self.gamma)

    def warm_up(self) -> Case:
        """The same kind of case on a 16 x 16 maze (imports, compiled-code cache; the benchmark worker runs it on
        the kernels the case itself runs on)."""
        return replace(self, size=16)


def default_cases(sizes: list[int]) -> list[Case]:
    """The cases of the issues: deterministic at gamma 1 and 0.99, slip 0.1 at gamma 0.99 (tol 1e-8);
    at 512, the expected-cost formulation with slip 0.1 on 10% oil cells and on every free cell,
    gamma 0.99 and 1; at 2048 and above, slip 0.2 on oil cells at gamma 0.99 and 1, tol 1e-6."""
    cases = []
    for n in sizes:
        if n >= 2048:
            cases.append(Case(n, "oil", 0.99, 1e-6, slip=0.2))
            cases.append(Case(n, "oil", 1.0, 1e-6, slip=0.2))
            cases.append(Case(n, "det", 1.0, 1e-6))
            continue
        cases.append(Case(n, "det", 1.0, 1e-8))
        cases.append(Case(n, "det", 0.99, 1e-8))
        cases.append(Case(n, "slip", 0.99, 1e-8))
        if n == 512:
            cases.extend(Case(n, kind, gamma, 1e-8, cost=True) for kind in ("oil", "slip") for gamma in (0.99, 1.0))
    return cases
