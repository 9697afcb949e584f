"""The candidate mazes of the tuner benchmark and their sites (true worlds), by the rules of
``benchmarks/tuner/RULES.md``.

Every candidate maze is drawn from a fixed seed with its *site*: the true world it is judged in
(how slippery its oil is, what a speed bump really costs, and the deadline). The drawn suites
(:mod:`mazeplan.bench.tuner.drawn`, the rule the benchmark runs) draw :func:`candidate` at their
kinds, sizes and worlds; the first rule's suites (:mod:`mazeplan.bench.tuner.first_rule`, kept as
data) are braided trade-off mazes (:func:`mazeplan.generate.tradeoff.braided`), rooms and
multi-modal mazes at 48 x 48, each in a drawn site.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mazeplan.distances import shortest_steps
from mazeplan.dynamics import Dynamics
from mazeplan.errors import MazeplanError
from mazeplan.maze import Maze
from mazeplan.rewards import RewardPolicy
from mazeplan.tune.scenario import DEFAULT_REFERENCE, DEFAULT_TRUE_DYNAMICS, Scenario

#: Side of a candidate unless another is asked for (every maze of the first rule).
SIZE = 48
#: Site levels: true slip on oil (uniform over the other three directions), the extra true cost of
#: entering a speed bump, and the deadline as a multiple of the obstacle-free shortest path.
SITE_SLIP = (0.2, 0.3, 0.4)
SITE_BUMP = (3.0, 6.0, 12.0)
SITE_SLACK = (1.25, 1.35)
#: Extra true cost of bumping into a wall.
WALL_COST = 2.0
#: The vendored Moving AI maps (Sturtevant 2012) the ``movingai`` kind crops: game maps, not generated ones.
MAPS_DIR = Path(__file__).resolve().parents[4] / "tests" / "data" / "movingai" / "maps"
MOVINGAI_MAPS = ("dao/arena2.map", "da2/ca_cave.map", "bg512/AR0011SR.map")
#: Kinds :func:`candidate` draws.
KINDS = ("braided", "rooms", "multi_modal", "multi_lane", "movingai")


@dataclass(frozen=True)
class Site:
    """The true world of one maze.

    Attributes:
        slip: Probability that a move started on oil slips (``uniform``: to one of the three other
            directions; ``sideways``: half to each side).
        bump: Extra cost of entering a speed bump (each move costs 1, a wall bump 2 more).
        slack: Deadline in moves as a multiple of the obstacle-free shortest path (rounded up);
            0 for the CLI's default horizon (``4 * shortest + rows + cols``), no deadline to speak of.
        slip_model: ``uniform`` or ``sideways``.
    """

    slip: float
    bump: float
    slack: float
    slip_model: str = "uniform"

    @property
    def is_default(self) -> bool:
        """Whether this is the CLI's default true world (:data:`DEFAULT_SITE`)."""
        return self == DEFAULT_SITE

    def scenario(self, maze: Maze) -> Scenario:
        """The scenario of ``maze`` at this site (:meth:`Scenario.default` for :data:`DEFAULT_SITE`)."""
        if self.is_default:
            return Scenario.default(maze)
        dynamics = Dynamics(connectivity=4, slip={"oil": self.slip}, slip_model=self.slip_model,
                            deterministic_all=True)
        reference = RewardPolicy(step=-1.0, goal=0.0, wall_bump=-WALL_COST,
                                 penalty={"speed_bump": -self.bump, "oil": 0.0}, name="reference")
        return Scenario(maze, dynamics, reference, int(math.ceil(self.slack * shortest_steps(maze))) if self.slack
                        else 0)

    def to_dict(self) -> dict[str, float | str]:
        """JSON-ready form."""
        out: dict[str, float | str] = {"slip": self.slip, "bump": self.bump, "slack": self.slack}
        if self.slip_model != "uniform":
            out["slip_model"] = self.slip_model
        return out


#: The CLI's default true world (:data:`~mazeplan.tune.scenario.DEFAULT_TRUE_DYNAMICS`, sideways slip 0.3
#: on oil, and :data:`~mazeplan.tune.scenario.DEFAULT_REFERENCE`, a speed bump 5 more, the default horizon).
DEFAULT_SITE = Site(float(DEFAULT_TRUE_DYNAMICS.slip["oil"]), -float(DEFAULT_REFERENCE.penalty["speed_bump"]), 0.0,
                    DEFAULT_TRUE_DYNAMICS.slip_model)
#: Share of a drawn suite's mazes (``worlds="mixed"``) judged in the CLI's default world.
DEFAULT_WORLD_SHARE = 1.0 / 3.0


def candidate(kind: str, seed: int, size: int = SIZE, worlds: str = "sites") -> tuple[Maze, Site]:
    """Candidate maze ``seed`` of ``kind`` (one of :data:`KINDS`), ``size`` x ``size``, and its site.

    ``worlds="sites"`` (the first rule) always draws a site; ``"mixed"`` (the drawn suites) judges
    the maze in the CLI's default world (:data:`DEFAULT_SITE`) with probability
    :data:`DEFAULT_WORLD_SHARE` (a coin of its own seed), else in the drawn site. The maze itself
    does not depend on ``worlds``.

    Example:
        >>> maze, site = candidate("braided", 2000)
        >>> maze.shape, maze.name, site.slip in SITE_SLIP
        ((48, 48), 'braided-48x48-s2000', True)
        >>> candidate("movingai", 7, 32)[0].name
        'movingai-32x32-s7'
    """
    from mazeplan.generate import multi_lane, multi_modal, rooms
    from mazeplan.generate.tradeoff import braided

    if worlds not in ("sites", "mixed"):
        raise ValueError(f"worlds must be 'sites' or 'mixed', got {worlds!r}")
    rng = np.random.default_rng([seed, 5])
    site = Site(float(rng.choice(SITE_SLIP)), float(rng.choice(SITE_BUMP)), float(rng.choice(SITE_SLACK)))
    if worlds == "mixed" and np.random.default_rng([seed, 6]).random() < DEFAULT_WORLD_SHARE:
        site = DEFAULT_SITE
    if kind == "braided":
        maze = braided(size, size, corridor_width=1 + seed % 2, seed=seed, loops=float(rng.uniform(0.2, 0.5)),
                       bump_bands=float(rng.uniform(0.15, 0.35)), oil_spills=float(rng.uniform(0.1, 0.25)))
    elif kind == "rooms":
        maze = rooms(size, size, room_size=int(rng.integers(4, 7)), seed=seed,
                     extra_doors=float(rng.uniform(0.2, 0.5)), bump_fraction=float(rng.uniform(0.08, 0.15)),
                     oil_fraction=float(rng.uniform(0.06, 0.12)))
    elif kind == "multi_modal":
        maze = multi_modal(size, size, seed=seed, wall_fraction=float(rng.uniform(0.15, 0.3)),
                           bump_fraction=float(rng.uniform(0.12, 0.25)), oil_fraction=float(rng.uniform(0.08, 0.18)))
    elif kind == "multi_lane":
        maze = multi_lane(size, size, lanes=int(rng.integers(3, 7)), seed=seed, lane_width=int(rng.integers(1, 3)))
    elif kind == "movingai":
        maze = _movingai(size, seed, rng)
    else:
        raise ValueError(f"unknown maze kind {kind!r}; expected one of {', '.join(KINDS)}")
    return maze, site


def _movingai(size: int, seed: int, rng: np.random.Generator) -> Maze:
    """A ``size`` x ``size`` window of a vendored Moving AI game map, with speed bumps and oil painted on:
    the map and the window's corner drawn from ``rng`` until the window's largest passable region
    holds at least 40 % of its cells (at most 200 draws)."""
    import scipy.ndimage as ndi

    from mazeplan.formats.movingai import MOVINGAI_LEGEND, parse_map
    from mazeplan.generate import painted

    grids = {}
    for _ in range(200):
        name = MOVINGAI_MAPS[int(rng.integers(len(MOVINGAI_MAPS)))]
        if name not in grids:
            path = MAPS_DIR / name
            if not path.is_file():
                raise MazeplanError(f"{path}: the vendored Moving AI map is missing (the movingai kind needs it)")
            passable = np.array([MOVINGAI_LEGEND[c].passable for c in range(len(MOVINGAI_LEGEND))])
            grids[name] = passable[parse_map(path.read_text(), str(path))]
        free = grids[name]
        r, c = int(rng.integers(free.shape[0] - size + 1)), int(rng.integers(free.shape[1] - size + 1))
        window = free[r:r + size, c:c + size].copy()
        window[[0, -1], :] = window[:, [0, -1]] = False
        labels, n = ndi.label(window)
        if n and np.bincount(labels.ravel())[1:].max() >= 0.4 * size * size:
            return painted(window, seed, bump_fraction=float(rng.uniform(0.08, 0.15)),
                           oil_fraction=float(rng.uniform(0.06, 0.12)), kind="movingai")
    raise MazeplanError(f"no {size} x {size} window of the Moving AI maps is 40 % one passable region")

