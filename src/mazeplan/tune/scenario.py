"""Scenario: the true world a design point is judged in, and the one way design points are evaluated.

A *design point* is the planner's knobs (its reward policy, gamma, theta, and the dynamics it
assumes). The planner solves its own MDP; the resulting policy is then evaluated exactly in the
scenario's true world: the true dynamics (for example slip 0.3 on oil, which the planner may not
know), the reference reward policy that says what a trip really costs, and a step horizon.

The default true world (:data:`DEFAULT_TRUE_DYNAMICS`, :data:`DEFAULT_REFERENCE`):

* 4-connected moves; a move started on oil goes sideways with probability 0.3 (half to each
  side); every other terrain is deterministic;
* each unit of move length costs 1 (time), entering a speed bump costs 5 more (it slows the
  robot), bumping into a wall costs 2 more, reaching the goal earns nothing;
* horizon: ``4 * shortest + rows + cols`` moves, ``shortest`` the obstacle-free shortest path;
* a point robot. With ``robot_radius`` R (cells), the scenario's maze is the maze inflated for a round
  robot of radius R (:meth:`Maze.inflated <mazeplan.maze.Maze.inflated>`): the planner plans, and the true
  world judges, the path of the robot's centre, which keeps farther than R from every obstacle.

The planner (``Scenario.planner``) is any :class:`~mazeplan.solve.Solver`. mazeplan's own
(:class:`~mazeplan.solve.dynamic_programming.DynamicProgramming`) solve the design points of one batch that
assume the same dynamics together (:func:`~mazeplan.solve.batch.solve_batch`, one shared model, each point from
its own goal-directed policy); any other solver solves one point at a time. Two are named by a word
(:data:`PLANNERS`, ``mazeplan tune --planner``): ``"fast"`` (default, :data:`FAST`) is exact policy iteration in
goal order; ``"paper"`` (:data:`PAPER`) is the paper's policy iteration (Gauss-Seidel evaluation in index order)
to each design's ``theta``, one solve per point (the one planner the design's ``theta`` reaches).
"""

from __future__ import annotations

import functools
import hashlib
import json
import time
import warnings
from collections import OrderedDict
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Any

import numpy as np

from mazeplan.distances import bfs_distances, shortest_steps
from mazeplan.dynamics import Dynamics
from mazeplan.errors import MazeplanError
from mazeplan.maze import Maze
from mazeplan.mdp.grid import GridMDP
from mazeplan.rewards import RewardPolicy
from mazeplan.rollout import policy_outcome, traced_path
from mazeplan.solve import ConvergenceWarning, PolicyIteration, Solver, goal_directed_policy
from mazeplan.solve.batch import solve_batch
from mazeplan.solve.dynamic_programming import DynamicProgramming
from mazeplan.solve.solution import Solution
from mazeplan.tune.outcome import Outcome
from mazeplan.values import is_number

DEFAULT_TRUE_DYNAMICS = Dynamics(connectivity=4, slip={"oil": 0.3}, slip_model="sideways", deterministic_all=True)
DEFAULT_REFERENCE = RewardPolicy(step=-1.0, goal=0.0, wall_bump=-2.0, penalty={"speed_bump": -5.0, "oil": 0.0},
                                 name="reference")
#: The default planner: exact policy iteration in goal order (see the module docstring).
FAST = PolicyIteration.fast(max_iter=1000)
#: The paper's policy iteration; each design's ``theta`` replaces its own (see the module docstring).
PAPER = PolicyIteration(theta=1e-4, max_iter=1000)
#: The planners named by a word (``mazeplan tune --planner``).
PLANNERS: dict[str, Solver] = {"fast": FAST, "paper": PAPER}
#: Judgements (success, return, steps, hits) of policies this process has judged, by (world, policy) digest.
_JUDGED: OrderedDict[tuple[str, bytes], tuple[float, float, float, dict[str, float]]] = OrderedDict()
_JUDGED_SIZE = 4096


@dataclass(frozen=True)
class Design:
    """What the planner is given: one design point turned into planner inputs.

    Attributes:
        rewards: The planner's own reward policy.
        gamma: The planner's discount in (0, 1].
        theta: The policy-evaluation threshold (used by the ``"paper"`` planner, :data:`PAPER`).
        dynamics: The dynamics the planner assumes (deterministic by default).
    """

    rewards: RewardPolicy
    gamma: float
    theta: float = 1e-4
    dynamics: Dynamics = field(default_factory=Dynamics.deterministic)


@dataclass(frozen=True, eq=False)
class Scenario:
    """A maze and the true world the robot will drive in.

    Attributes:
        maze: The maze.
        true_dynamics: How moves really behave.
        reference: What a trip really costs (its ``step`` per unit length, terrain penalties...).
        horizon: Step horizon of the exact evaluation (0: ``4 * shortest + rows + cols``).
        planner: The :class:`~mazeplan.solve.Solver` that plans each design (see the module docstring); a
            word of :data:`PLANNERS` (``"fast"``, ``"paper"``) is taken as the solver it names.
        robot_radius: The robot's radius in cells (0: a point); the maze given is inflated by it.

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
    planner: Solver = FAST
    robot_radius: float = 0.0

    def __post_init__(self) -> None:
        self.maze.check_apart()
        if not (is_number(self.robot_radius) and self.robot_radius >= 0):
            raise MazeplanError(f"robot_radius must be a number of cells >= 0, got {self.robot_radius!r}")
        if self.robot_radius > 0:
            object.__setattr__(self, "maze", self.maze.inflated(float(self.robot_radius)))
        if self.horizon == 0:
            h, w = self.maze.shape
            object.__setattr__(self, "horizon", 4 * self.shortest + h + w)
        if not (isinstance(self.horizon, (int, np.integer)) and self.horizon > 0):
            raise MazeplanError(f"scenario horizon must be a positive number of steps, got {self.horizon!r}")
        object.__setattr__(self, "planner", planner_of(self.planner))
        self.reference.entry_rewards(self.maze.legend)
        self.true_dynamics.slip_by_code(self.maze.legend)

    @classmethod
    def default(cls, maze: Maze) -> Scenario:
        """The documented default true world on ``maze``."""
        return cls(maze)

    @cached_property
    def from_start(self) -> np.ndarray:
        """4-connected move counts from the start to every cell (-1 where unreachable), searched once per
        scenario: the default horizon and the ordinal model's maze and context features read it (a pickled
        scenario leaves it behind: workers never read it).  # [H, W]"""
        return bfs_distances(self.maze, self.maze.start)

    @property
    def shortest(self) -> int:
        """Fewest 4-connected moves from start to goal, ignoring terrain costs; a clear error if none."""
        return shortest_steps(self.maze, self.from_start)

    def __getstate__(self) -> dict[str, Any]:
        """The fields and caches but :attr:`from_start` (a pickled scenario goes to workers)."""
        return {k: v for k, v in self.__dict__.items() if k != "from_start"}

    def world(self) -> GridMDP:
        """The true world as an MDP (gamma 1: the true return is undiscounted)."""
        return GridMDP(self.maze, self.reference, self.true_dynamics, 1.0)

    @property
    def planner_name(self) -> str:
        """What identifies the planner in a study's key and store: its word (``"fast"``, ``"paper"``) for the
        solvers of :data:`PLANNERS`, else the solver's ``repr`` (a frozen config's repr lists its settings)."""
        return next((word for word, solver in PLANNERS.items() if solver == self.planner), repr(self.planner))

    @cached_property
    def key(self) -> str:
        """A digest of the maze and the true world."""
        h = hashlib.sha1()
        m = self.maze
        h.update(m.terrain.tobytes())
        h.update(json.dumps([m.terrain.shape, m.start, m.goal, m.legend.names, self.to_dict()],
                            sort_keys=True, default=str).encode())
        return h.hexdigest()

    def plan(self, designs: Sequence[Design]) -> list[tuple[Solution, GridMDP]]:
        """Solve the planner's own MDP of each design: (Solution, planner MDP) in input order."""
        for d in designs:
            if d.dynamics.connectivity != self.true_dynamics.connectivity:
                raise MazeplanError("the planner's connectivity must match the true world's")
        out: list[tuple[Solution, GridMDP] | None] = [None] * len(designs)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ConvergenceWarning)
            batched = self._batch_solver
            if batched is None:
                for i, d in enumerate(designs):
                    mdp = GridMDP(self.maze, d.rewards, d.dynamics, d.gamma)
                    solver = replace(PAPER, theta=d.theta) if self.planner == PAPER else self.planner
                    out[i] = (solver.solve(mdp), mdp)
            else:
                groups: dict[Dynamics, list[int]] = {}
                for i, d in enumerate(designs):
                    groups.setdefault(d.dynamics, []).append(i)
                for dynamics, rows in groups.items():
                    first = designs[rows[0]]
                    mdp = GridMDP(self.maze, first.rewards, dynamics, first.gamma)
                    rewards = [mdp.expected_rewards(designs[i].rewards) for i in rows]
                    # each point starts from its own goal-directed policy, as its separate solve would (on
                    # deterministic dynamics solve_batch would start all from the first's, and where the
                    # planner sees ties the policy it ends with, and so its true outcome, would then
                    # depend on the batch it was solved in)
                    starts = np.array([goal_directed_policy(mdp, r) for r in rewards])
                    sols = solve_batch(mdp, rewards, [designs[i].gamma for i in rows], solver=batched,
                                       initial_policy=starts)
                    for i, sol in zip(rows, sols):
                        out[i] = (sol, mdp)
        return [o for o in out if o is not None]

    @property
    def _batch_solver(self) -> DynamicProgramming | None:
        """The planner if the designs that assume the same dynamics are solved together, else None (see the
        module docstring)."""
        if isinstance(self.planner, DynamicProgramming) and self.planner != PAPER:
            return self.planner
        return None

    def judge(self, policy: np.ndarray) -> tuple[float, float, float, dict[str, float]]:
        """(success probability, expected true return, expected steps, terrain hits) of a policy;
        a policy this process already judged in this world is answered from memory."""
        key = (self.key, hashlib.sha1(np.ascontiguousarray(policy).tobytes()).digest())
        judged = _JUDGED.get(key)
        if judged is None:
            po = policy_outcome(self.world(), policy, self.horizon, gamma=1.0)
            judged = (po.success_probability, po.expected_return, po.expected_steps, dict(po.expected_hits))
            _JUDGED[key] = judged
            if len(_JUDGED) > _JUDGED_SIZE:
                _JUDGED.popitem(last=False)
        return judged

    def evaluate_many(self, designs: Sequence[Design]) -> list[Outcome]:
        """Plan with each design and judge its policy exactly in the true world (one batched solve
        per assumed dynamics with the fast planner); outcomes in input order."""
        if not designs:
            return []
        t0 = time.perf_counter()
        planned = self.plan(designs)
        share = (time.perf_counter() - t0) / len(designs)
        out = []
        for solution, mdp in planned:
            path = traced_path(mdp, solution.policy)
            sp, ret, steps, hits = self.judge(solution.policy)
            seconds = share if self._batch_solver is not None else solution.seconds
            out.append(Outcome(sp, ret, steps, dict(hits), path.steps, path.reached, int(solution.iterations),
                               int(solution.sweeps), seconds, bool(solution.converged)))
        return out

    def evaluate(self, design: Design) -> Outcome:
        """:meth:`evaluate_many` of one design."""
        return self.evaluate_many([design])[0]

    def to_dict(self) -> dict[str, Any]:
        """The true world (not the maze) as JSON-ready data, the ``--scenario FILE`` format."""
        return world_to_dict(self.true_dynamics, self.reference, self.horizon, self.robot_radius)


def planner_of(planner: Solver | str) -> Solver:
    """``planner`` itself if it is a :class:`~mazeplan.solve.Solver`, the solver a word of :data:`PLANNERS`
    names, or a clear error.

    Example:
        >>> planner_of("paper") == PAPER, planner_of(FAST) is FAST
        (True, True)
    """
    if isinstance(planner, str):
        if planner not in PLANNERS:
            raise MazeplanError(f"planner must be one of {', '.join(PLANNERS)} or a Solver, got {planner!r}")
        return PLANNERS[planner]
    if not isinstance(planner, Solver):
        raise MazeplanError(f"planner must be a Solver (a name and solve(mdp)) or one of {', '.join(PLANNERS)}, "
                            f"got {type(planner).__name__}")
    return planner


def world_to_dict(dynamics: Dynamics, reference: RewardPolicy, horizon: int | None,
                  robot_radius: float = 0.0) -> dict[str, Any]:
    """The ``--scenario`` JSON of a true world (``robot_radius`` only when a robot is not a point, so that the
    digests of point-robot studies stored before it existed stay the same)."""
    return {
        "true_dynamics": {"connectivity": dynamics.connectivity, "slip": dict(dynamics.slip),
                          "slip_model": dynamics.slip_model, "deterministic_all": dynamics.deterministic_all},
        "reference": {"step": reference.step, "goal": reference.goal, "wall_bump": reference.wall_bump,
                      "penalty": dict(reference.penalty)},
        "horizon": horizon,
        **({"robot_radius": robot_radius} if robot_radius else {}),
    }


def default_world_text() -> str:
    """The default true world in words, for ``--help``.

    Example:
        >>> default_world_text()[:70]
        'default: 4-connected, slip oil=0.3 (sideways), other terrain does not '
    """
    d, r = DEFAULT_TRUE_DYNAMICS, DEFAULT_REFERENCE
    slip = ", ".join(f"{k}={v:g}" for k, v in d.slip.items())
    penalty = ", ".join(f"{k}={v:g}" for k, v in r.penalty.items())
    return (f"default: {d.connectivity}-connected, slip {slip} ({d.slip_model}), other terrain "
            f"{'does not slip' if d.deterministic_all else 'slips as declared'}; reference step {r.step:g}, goal "
            f"{r.goal:g}, wall bump {r.wall_bump:g}, penalty {penalty}; horizon 4 x shortest path + rows + cols "
            "moves; a point robot (robot_radius 0, in cells). A file's fields merge over these, field by field")


def scenario_from_dict(data: Mapping[str, Any], maze: Maze, source: str = "<scenario>",
                       planner: Solver | str = "fast") -> Scenario:
    """A Scenario on ``maze`` from ``--scenario`` JSON, merged field by field over the documented default
    world (:data:`DEFAULT_TRUE_DYNAMICS`, :data:`DEFAULT_REFERENCE`; the ``slip`` and ``penalty`` maps
    key by key), so that a file naming one field changes that field only. Types are strict: a bool must
    be a JSON bool, a number a JSON number; any other value is one error naming the field.

    Example:
        >>> from mazeplan import parse_text
        >>> sc = scenario_from_dict({"horizon": 12, "true_dynamics": {"slip": {"speed_bump": 0.1}}}, parse_text("S..G"))
        >>> sc.horizon, dict(sc.true_dynamics.slip) == {**DEFAULT_TRUE_DYNAMICS.slip, "speed_bump": 0.1}
        (12, True)
    """
    if not isinstance(data, Mapping):
        raise MazeplanError(f"{source}: a scenario must be a JSON object")
    default = world_to_dict(DEFAULT_TRUE_DYNAMICS, DEFAULT_REFERENCE, None, robot_radius=0.0)
    default["robot_radius"] = 0.0
    unknown = set(data) - set(default)
    if unknown:
        raise MazeplanError(f"{source}: unknown scenario keys {sorted(unknown)}; "
                            f"expected {', '.join(default)}")
    dynamics = _part("true_dynamics", Dynamics, data, default, source)
    reference = _part("reference", functools.partial(RewardPolicy, name="reference"), data, default, source)
    horizon = data.get("horizon")
    if horizon is not None and not (is_number(horizon) and float(horizon).is_integer()):
        raise MazeplanError(f"{source}: horizon must be a whole number of steps (or null: the default), "
                            f"got {horizon!r}")
    radius = data.get("robot_radius")
    radius = 0.0 if radius is None else radius
    if not (is_number(radius) and radius >= 0):
        raise MazeplanError(f"{source}: robot_radius must be a number of cells >= 0 (or null: a point), got "
                            f"{radius!r}")
    try:
        return Scenario(maze, dynamics, reference, 0 if horizon is None else int(horizon), planner_of(planner),
                        float(radius))
    except MazeplanError as err:
        raise MazeplanError(f"{source}: {err}") from None


def _part(part: str, make: Callable[..., Any], data: Mapping[str, Any], default: Mapping[str, Any],
          source: str) -> Any:
    """``make(**fields)``: the fields of ``data[part]`` over ``default[part]`` (maps merged key by key)."""
    given = data.get(part)
    fields = dict(default[part])
    if given is not None and not isinstance(given, Mapping):
        raise MazeplanError(f"{source}: {part} must be a JSON object with fields {', '.join(fields)}, "
                            f"got {type(given).__name__}")
    for key, value in (given or {}).items():
        if key not in fields:
            raise MazeplanError(f"{source}: {part}: unknown field {key!r}; expected {', '.join(fields)}")
        fields[key] = {**fields[key], **value} if isinstance(fields[key], Mapping) and isinstance(value, Mapping) \
            else value
    try:
        return make(**fields)
    except MazeplanError as err:
        raise MazeplanError(f"{source}: {part}: {err}") from None
