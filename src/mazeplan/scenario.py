"""Scenario: the true world a design point is judged in, and the order on outcomes.

A *design point* is the planner's knobs (its reward policy, gamma, theta, and the dynamics it
assumes). The planner solves its own MDP; the resulting policy is then evaluated exactly in the
scenario's true world: the true dynamics (for example slip 0.3 on oil, which the planner may not
know), the reference reward policy that says what a trip really costs, and a step horizon.

The default true world (:data:`DEFAULT_TRUE_DYNAMICS`, :data:`DEFAULT_REFERENCE`):

* 4-connected moves; a move started on oil goes sideways with probability 0.3 (half to each
  side); every other terrain is deterministic;
* each unit of move length costs 1 (time), entering a speed bump costs 5 more (it slows the
  robot), bumping into a wall costs 2 more, reaching the goal earns nothing;
* horizon: ``4 * shortest + rows + cols`` moves, ``shortest`` the obstacle-free shortest path.

Outcomes are ordered (:func:`compare`): higher success probability first (a difference of at
most ``1e-3`` is no difference), then higher expected true return, then lower planning cost
(sweeps). The order is partial: ties and two failures are incomparable.
"""

from __future__ import annotations

import math
import time
import warnings
from collections import deque
from collections.abc import Mapping
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from mazeplan.dynamics import Dynamics
from mazeplan.errors import MazeplanError
from mazeplan.maze import Maze
from mazeplan.mdp.grid import GridMDP
from mazeplan.rewards import RewardPolicy
from mazeplan.rollout import greedy_path, policy_outcome
from mazeplan.solve import ConvergenceWarning, PolicyIteration

#: Success probabilities closer than this are equal.
SUCCESS_TOL = 1e-3
#: Relative tolerance below which two expected returns are equal.
RETURN_RTOL = 1e-9
#: Success probability at or below which a design point has failed.
FAILURE_LEVEL = SUCCESS_TOL

DEFAULT_TRUE_DYNAMICS = Dynamics(connectivity=4, slip={"oil": 0.3}, slip_model="sideways", deterministic_all=True)
DEFAULT_REFERENCE = RewardPolicy(step=-1.0, goal=0.0, wall_bump=-2.0, penalty={"speed_bump": -5.0, "oil": 0.0},
                                 name="reference")


def shortest_steps(maze: Maze) -> int:
    """Fewest 4-connected moves from start to goal, ignoring terrain costs; a clear error if none.

    Example:
        >>> from mazeplan import parse_text
        >>> shortest_steps(parse_text("S.b\\n#.G"))
        3
    """
    dist = bfs_distances(maze, maze.start)
    d = int(dist[maze.goal])
    if d < 0:
        raise MazeplanError(f"maze {maze.name!r}: the goal {maze.goal} cannot be reached from the start {maze.start}")
    return d


def bfs_distances(maze: Maze, source: tuple[int, int], allowed: np.ndarray | None = None) -> np.ndarray:
    """4-connected move counts from ``source`` to every cell (-1 where unreachable).  # [H, W]

    ``allowed`` [H, W] bool restricts the cells that may be entered (default: the passable ones).
    """
    ok = maze.passable if allowed is None else allowed & maze.passable
    h, w = ok.shape
    dist = np.full((h, w), -1, dtype=np.int64)
    dist[source] = 0
    queue = deque([source])
    while queue:
        r, c = queue.popleft()
        for nr, nc in ((r - 1, c), (r + 1, c), (r, c - 1), (r, c + 1)):
            if 0 <= nr < h and 0 <= nc < w and ok[nr, nc] and dist[nr, nc] < 0:
                dist[nr, nc] = dist[r, c] + 1
                queue.append((nr, nc))
    return dist


@dataclass(frozen=True)
class Design:
    """What the planner is given: one design point turned into planner inputs.

    Attributes:
        rewards: The planner's own reward policy.
        gamma: The planner's discount in (0, 1].
        theta: The policy-evaluation threshold.
        dynamics: The dynamics the planner assumes (deterministic by default).
    """

    rewards: RewardPolicy
    gamma: float
    theta: float = 1e-4
    dynamics: Dynamics = field(default_factory=Dynamics.deterministic)


@dataclass(frozen=True)
class Outcome:
    """What a design point achieved in the true world.

    Attributes:
        success_probability: Probability of reaching the goal within the horizon.
        expected_true_return: Expected reference reward accumulated within the horizon (undiscounted).
        expected_steps: Expected moves until the goal or the horizon.
        terrain_hits: Expected cells entered, by terrain name (free not counted).
        path_steps: Moves of the planner's greedy path (its own, intended moves).
        reached: Whether that greedy path reaches the goal.
        iterations: Policy-iteration improvement steps of the planner.
        sweeps: Bellman sweeps of the planner.
        seconds: Planning wall time.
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


@dataclass(frozen=True, eq=False)
class Scenario:
    """A maze and the true world the robot will drive in.

    Attributes:
        maze: The maze.
        true_dynamics: How moves really behave.
        reference: What a trip really costs (its ``step`` per unit length, terrain penalties...).
        horizon: Step horizon of the exact evaluation.

    Example:
        >>> from mazeplan import parse_text
        >>> sc = Scenario.default(parse_text("S.b.\\n....\\n...G"))
        >>> d = Design(RewardPolicy(penalty={"speed_bump": -10.0}), gamma=0.99)
        >>> o = sc.evaluate(d)
        >>> o.success_probability, o.expected_true_cost, o.terrain_hits["speed_bump"]
        (1.0, 5.0, 0.0)
    """

    maze: Maze
    true_dynamics: Dynamics = DEFAULT_TRUE_DYNAMICS
    reference: RewardPolicy = DEFAULT_REFERENCE
    horizon: int = 0

    def __post_init__(self) -> None:
        if self.horizon == 0:
            h, w = self.maze.shape
            object.__setattr__(self, "horizon", 4 * shortest_steps(self.maze) + h + w)
        if not (isinstance(self.horizon, (int, np.integer)) and self.horizon > 0):
            raise MazeplanError(f"scenario horizon must be a positive number of steps, got {self.horizon!r}")
        self.reference.entry_rewards(self.maze.legend)
        self.true_dynamics.slip_by_code(self.maze.legend)

    @classmethod
    def default(cls, maze: Maze) -> Scenario:
        """The documented default true world on ``maze``."""
        return cls(maze)

    def world(self) -> GridMDP:
        """The true world as an MDP (gamma 1: the true return is undiscounted)."""
        return GridMDP(self.maze, self.reference, self.true_dynamics, 1.0)

    def plan_policy(self, design: Design) -> tuple[np.ndarray, Any, GridMDP]:
        """Solve the planner's own MDP: (policy [S], Solution, planner MDP)."""
        if design.dynamics.connectivity != self.true_dynamics.connectivity:
            raise MazeplanError("the planner's connectivity must match the true world's")
        mdp = GridMDP(self.maze, design.rewards, design.dynamics, design.gamma)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ConvergenceWarning)
            solution = PolicyIteration(theta=design.theta, max_iter=1000).solve(mdp)
        return solution.policy, solution, mdp

    def judge(self, policy: np.ndarray) -> tuple[float, float, float, dict[str, float]]:
        """(success probability, expected true return, expected steps, terrain hits) of a policy."""
        po = policy_outcome(self.world(), policy, self.horizon, gamma=1.0)
        return po.success_probability, po.expected_return, po.expected_steps, dict(po.expected_hits)

    def evaluate(self, design: Design) -> Outcome:
        """Plan with ``design`` and judge the policy exactly in the true world."""
        t0 = time.perf_counter()
        policy, solution, mdp = self.plan_policy(design)
        seconds = time.perf_counter() - t0
        path = greedy_path(mdp, policy)
        sp, ret, steps, hits = self.judge(policy)
        return Outcome(sp, ret, steps, hits, path.steps, path.reached, int(solution.iterations),
                       int(solution.sweeps), seconds, bool(solution.converged))

    def to_dict(self) -> dict[str, Any]:
        """The true world (not the maze) as JSON-ready data, the ``--scenario FILE`` format."""
        return world_to_dict(self.true_dynamics, self.reference, self.horizon)


def world_to_dict(dynamics: Dynamics, reference: RewardPolicy, horizon: int | None) -> dict[str, Any]:
    """The ``--scenario`` JSON of a true world."""
    return {
        "true_dynamics": {"connectivity": dynamics.connectivity, "slip": dict(dynamics.slip),
                          "slip_model": dynamics.slip_model, "deterministic_all": dynamics.deterministic_all},
        "reference": {"step": reference.step, "goal": reference.goal, "wall_bump": reference.wall_bump,
                      "penalty": dict(reference.penalty)},
        "horizon": horizon,
    }


def scenario_from_dict(data: Mapping[str, Any], maze: Maze, source: str = "<scenario>") -> Scenario:
    """A Scenario on ``maze`` from ``--scenario`` JSON; missing parts take the defaults.

    Example:
        >>> from mazeplan import parse_text
        >>> scenario_from_dict({"horizon": 12}, parse_text("S..G")).horizon
        12
    """
    if not isinstance(data, Mapping):
        raise MazeplanError(f"{source}: a scenario must be a JSON object")
    unknown = set(data) - {"true_dynamics", "reference", "horizon"}
    if unknown:
        raise MazeplanError(f"{source}: unknown scenario keys {sorted(unknown)}; "
                            "expected true_dynamics, reference, horizon")
    try:
        dyn = data.get("true_dynamics")
        dynamics = DEFAULT_TRUE_DYNAMICS if dyn is None else Dynamics(**dyn)
        ref = data.get("reference")
        reference = DEFAULT_REFERENCE if ref is None else RewardPolicy(**{**ref, "name": "reference"})
    except TypeError as err:
        raise MazeplanError(f"{source}: {err}") from None
    horizon = data.get("horizon") or 0
    try:
        return Scenario(maze, dynamics, reference, horizon)
    except MazeplanError as err:
        raise MazeplanError(f"{source}: {err}") from None
