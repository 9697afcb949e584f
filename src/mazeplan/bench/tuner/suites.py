"""The tuner benchmark's suites, generated and chosen by the rules of ``benchmarks/tuner/RULES.md``.

Every candidate maze is drawn from a fixed seed with its *site*: the true world it is judged in
(how slippery its oil is, what a speed bump really costs, and the deadline). Training and test
mazes are braided trade-off mazes (:func:`mazeplan.generate.tradeoff.braided`); the
out-of-distribution mazes are rooms and multi-modal mazes of the same size. Which candidates
enter a suite is decided from their ground truth alone (:mod:`mazeplan.bench.tuner.select`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from mazeplan.distances import shortest_steps
from mazeplan.dynamics import Dynamics
from mazeplan.maze import Maze
from mazeplan.rewards import RewardPolicy
from mazeplan.tune.scenario import Scenario

#: Side of every suite maze.
SIZE = 48
#: Site levels: true slip on oil (uniform over the other three directions), the extra true cost of
#: entering a speed bump, and the deadline as a multiple of the obstacle-free shortest path.
SITE_SLIP = (0.2, 0.3, 0.4)
SITE_BUMP = (3.0, 6.0, 12.0)
SITE_SLACK = (1.25, 1.35)
#: Extra true cost of bumping into a wall.
WALL_COST = 2.0
#: Suite -> (maze kinds in turn, first seed, mazes wanted).
SUITES: dict[str, tuple[tuple[str, ...], int, int]] = {
    "training": (("braided",), 1000, 16),
    "test": (("braided",), 2000, 8),
    "ood": (("rooms", "multi_modal"), 3000, 4),
}


@dataclass(frozen=True)
class Site:
    """The true world of one maze.

    Attributes:
        slip: Probability that a move started on oil goes to one of the three other directions.
        bump: Extra cost of entering a speed bump (each move costs 1, a wall bump 2 more).
        slack: Deadline in moves as a multiple of the obstacle-free shortest path (rounded up).
    """

    slip: float
    bump: float
    slack: float

    def scenario(self, maze: Maze) -> Scenario:
        """The scenario of ``maze`` at this site."""
        dynamics = Dynamics(connectivity=4, slip={"oil": self.slip}, slip_model="uniform", deterministic_all=True)
        reference = RewardPolicy(step=-1.0, goal=0.0, wall_bump=-WALL_COST,
                                 penalty={"speed_bump": -self.bump, "oil": 0.0}, name="reference")
        return Scenario(maze, dynamics, reference, int(math.ceil(self.slack * shortest_steps(maze))))

    def to_dict(self) -> dict[str, float]:
        """JSON-ready form."""
        return {"slip": self.slip, "bump": self.bump, "slack": self.slack}


def candidate(kind: str, seed: int) -> tuple[Maze, Site]:
    """Candidate maze ``seed`` of ``kind`` (``braided``, ``rooms`` or ``multi_modal``) and its site.

    Example:
        >>> maze, site = candidate("braided", 2000)
        >>> maze.shape, maze.name, site.slip in SITE_SLIP
        ((48, 48), 'braided-48x48-s2000', True)
    """
    from mazeplan.generate import multi_modal, rooms
    from mazeplan.generate.tradeoff import braided

    rng = np.random.default_rng([seed, 5])
    site = Site(float(rng.choice(SITE_SLIP)), float(rng.choice(SITE_BUMP)), float(rng.choice(SITE_SLACK)))
    if kind == "braided":
        maze = braided(SIZE, SIZE, corridor_width=1 + seed % 2, seed=seed, loops=float(rng.uniform(0.2, 0.5)),
                       bump_bands=float(rng.uniform(0.15, 0.35)), oil_spills=float(rng.uniform(0.1, 0.25)))
    elif kind == "rooms":
        maze = rooms(SIZE, SIZE, room_size=int(rng.integers(4, 7)), seed=seed,
                     extra_doors=float(rng.uniform(0.2, 0.5)), bump_fraction=float(rng.uniform(0.08, 0.15)),
                     oil_fraction=float(rng.uniform(0.06, 0.12)))
    elif kind == "multi_modal":
        maze = multi_modal(SIZE, SIZE, seed=seed, wall_fraction=float(rng.uniform(0.15, 0.3)),
                           bump_fraction=float(rng.uniform(0.12, 0.25)), oil_fraction=float(rng.uniform(0.08, 0.18)))
    else:
        raise ValueError(f"unknown maze kind {kind!r}")
    return maze, site


def candidates(suite: str, count: int) -> list[tuple[Maze, Site]]:
    """The first ``count`` candidates of ``suite``, in the order the rules consider them."""
    kinds, first, _ = SUITES[suite]
    return [candidate(kinds[i % len(kinds)], first + i) for i in range(count)]
