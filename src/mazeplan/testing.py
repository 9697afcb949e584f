"""Contract checks users can run on their own solvers, strategies and engines (after dm_env's
``test_utils`` and scikit-learn's ``check_estimator``).

:func:`check_solver` runs a :class:`~mazeplan.solve.protocol.Solver` on seeded generated mazes
(deterministic and slippery, gamma 0.9, 0.99 and 1, walled-off cells) and checks what every
solver owes: values within its tolerance of the optimal ones (exact policy iteration, checked in
turn against a SuperLU solve of its own policy), its policy's own values (exact evaluation) close
to its values, 0 and action -1 at terminal states, -inf and -1 where the goal cannot surely be
reached at gamma = 1, the same numbers from :func:`~mazeplan.solve.batch.solve_batch` (for solvers built on
:class:`~mazeplan.solve.dynamic_programming.DynamicProgramming`), and a
:class:`~mazeplan.solve.ConvergenceWarning` with ``converged=False`` at ``max_iter=1``.

:func:`check_strategy` runs a tuner :class:`~mazeplan.tune.strategies.Strategy` on a small discrete
space: valid points, never more than asked for, the same proposals from the same seed and results,
a restart that forgets the last search, and a study that ends within the space's size.
:func:`check_engine` runs an :class:`~mazeplan.tune.engines.Engine`: results in the order of the
items, an empty map, and a study whose trials equal an inline study's.
"""

from __future__ import annotations

import copy
import dataclasses
import warnings
from collections.abc import Iterator

import numpy as np

from mazeplan.dynamics import Dynamics
from mazeplan.maze import Maze
from mazeplan.mdp.grid import GridMDP
from mazeplan.rewards import RewardPolicy
from mazeplan.solve import ConvergenceWarning
from mazeplan.solve.batch import solve_batch
from mazeplan.solve.dynamic_programming import DynamicProgramming
from mazeplan.solve.evaluation import evaluate_policy
from mazeplan.solve.policy_iteration import PolicyIteration
from mazeplan.solve.protocol import Solver
from mazeplan.tune.engines import Engine, InlineEngine
from mazeplan.tune.outcome import Outcome
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import DesignSpace, Knob
from mazeplan.tune.strategies.base import Strategy
from mazeplan.tune.study import FrozenTrial, create_study


def generated_mdps(n: int = 12, seed: int = 0) -> Iterator[GridMDP]:
    """``n`` seeded small grid MDPs: walls (some cells walled off), oil, speed bumps, slip or not,
    4 or 8 moves, gamma 0.9, 0.99 or 1."""
    rng = np.random.default_rng(seed)
    for i in range(n):
        h, w = int(rng.integers(3, 9)), int(rng.integers(3, 9))
        terrain = rng.choice(4, size=(h, w), p=[0.6, 0.2, 0.1, 0.1]).astype(np.int8)
        terrain[0, 0] = terrain[-1, -1] = 0
        slip = (0.0, 0.1, 0.3)[i % 3]
        dynamics = Dynamics(connectivity=(4, 8)[i % 2], slip={"free": slip, "oil": 0.3}, deterministic_all=True)
        rewards = RewardPolicy(goal=float(rng.choice([0.0, 10.0, 200.0])), penalty={"oil": -float(rng.integers(0, 5))})
        yield GridMDP(Maze(terrain, (0, 0), (h - 1, w - 1)), rewards, dynamics, (0.9, 0.99, 1.0)[i % 3])


def check_solver(solver: Solver, n: int = 12, seed: int = 0, atol: float = 1e-5) -> None:
    """Raise AssertionError where ``solver`` breaks the solver contract (see the module docstring).

    ``atol`` bounds ``|V - V*|`` relative to max(1, max ``|V*|``) and to the horizon 1 / (1 - gamma).

    Example:
        >>> from mazeplan import ValueIteration
        >>> check_solver(ValueIteration(theta=1e-10), n=3)
    """
    if not isinstance(solver, Solver):
        raise AssertionError(f"{type(solver).__name__} is not a Solver (name, solve)")
    reference = PolicyIteration(evaluation="exact", order="goal", theta=1e-12)
    for i, mdp in enumerate(generated_mdps(n, seed)):
        what = f"maze {i} ({mdp.maze.shape[0]} x {mdp.maze.shape[1]}, gamma {mdp.gamma:g})"
        best = reference.solve(mdp)
        sol = solver.solve(mdp)
        _check_shapes(sol, mdp, what)
        finite = np.isfinite(best.values)
        horizon = 1.0 if mdp.gamma == 1.0 else 1.0 / (1.0 - mdp.gamma)
        bound = atol * max(1.0, float(np.abs(best.values[finite]).max(initial=0.0))) * horizon
        if not np.array_equal(np.isfinite(sol.values), finite):
            raise AssertionError(f"{what}: -inf states differ from those that cannot surely reach the goal")
        err = float(np.abs(sol.values[finite] - best.values[finite]).max(initial=0.0))
        if err > bound:
            raise AssertionError(f"{what}: values {err:.3g} from the optimal ones (allowed {bound:.3g})")
        own = evaluate_policy(mdp, np.where(sol.policy < 0, 0, sol.policy))
        gap = float(np.abs(own[finite] - best.values[finite]).max(initial=0.0))
        if gap > bound:
            raise AssertionError(f"{what}: its policy's exact values are {gap:.3g} from the optimal ones")
        if isinstance(solver, DynamicProgramming):
            batched = solve_batch(mdp, solver=solver)[0]
            if not np.array_equal(batched.values, sol.values):
                raise AssertionError(f"{what}: solve_batch gives other values than solve")
    if isinstance(solver, DynamicProgramming):
        _check_limit(solver)


def _check_shapes(sol: object, mdp: GridMDP, what: str) -> None:
    values, policy = np.asarray(sol.values), np.asarray(sol.policy)  # type: ignore[attr-defined]
    if values.shape != (mdp.n_states,) or policy.shape != (mdp.n_states,):
        raise AssertionError(f"{what}: values and policy must be [S] = ({mdp.n_states},)")
    goal = mdp.goal_state
    if values[goal] != 0.0 or policy[goal] != -1:
        raise AssertionError(f"{what}: the terminal goal must have value 0 and action -1")
    stuck = ~np.isfinite(values)
    if (policy[stuck] != -1).any() or (values[stuck] != -np.inf).any():
        raise AssertionError(f"{what}: states that cannot reach the goal must have value -inf and action -1")
    live = np.isfinite(values) & (np.arange(mdp.n_states) != goal)
    if ((policy[live] < 0) | (policy[live] >= mdp.n_actions)).any():
        raise AssertionError(f"{what}: every other state needs an action in 0..{mdp.n_actions - 1}")


def _check_limit(solver: DynamicProgramming) -> None:
    """One iteration is too few where the optimal policy leaves the goal-directed start (a room, and a
    slippery corridor whose bumps cost more than the goal is worth): a warning and converged=False."""
    terrain = np.full((3, 23), 1, dtype=np.int8)
    terrain[:, :3] = 0
    terrain[0, 3:] = 3
    terrain[0, -1] = 0
    maze = Maze(terrain, (1, 0), (0, 22))
    rewards = RewardPolicy(step=0.0, goal=1.0, wall_bump=-1.0, penalty={"oil": 0.0})
    mdp = GridMDP(maze, rewards, Dynamics(slip={"oil": 0.5}, deterministic_all=True), 0.9)
    limited = dataclasses.replace(solver, max_iter=1)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        sol = limited.solve(mdp)
    if sol.converged or not any(issubclass(w.category, ConvergenceWarning) for w in caught):
        raise AssertionError(f"{solver.name} at max_iter=1 must warn (ConvergenceWarning) and set converged=False")


#: A 4 x 5 maze with a bump to weigh and an oil patch to slip on: what the tuner checks run on.
_TUNE_MAZE = Maze(np.array([[0, 0, 0, 2, 0], [0, 1, 0, 3, 0], [0, 0, 0, 0, 0], [3, 1, 2, 0, 0]], dtype=np.int8),
                  (0, 0), (3, 4))
#: 12 points: a bump penalty that decides the route, and gamma.
_TUNE_SPACE = DesignSpace([Knob("penalty.speed_bump", (0.0, -2.0, -10.0)), Knob("gamma", (0.5, 0.9, 0.99, 0.999))])


def check_strategy(strategy: Strategy, space: DesignSpace | None = None, seed: int = 0) -> None:
    """Raise AssertionError where ``strategy`` (not yet started) breaks the strategy contract (see the module
    docstring) on a discrete ``space`` of knobs for a bump and oil maze (default: bump penalty x gamma, 12
    points). It is copied before each search, so the instance given is left as it was.

    Example:
        >>> from mazeplan.tune.strategies import make_strategy
        >>> check_strategy(make_strategy("random"))
    """
    if not isinstance(strategy, Strategy):
        raise AssertionError(f"{type(strategy).__name__} is not a Strategy (start, ask, tell)")
    if not (isinstance(strategy.name, str) and strategy.name):
        raise AssertionError(f"{type(strategy).__name__}.name must be a non-empty string")
    space = space or _TUNE_SPACE
    scenario = Scenario.default(_TUNE_MAZE)
    first = _proposals(copy.deepcopy(strategy), space, scenario, seed)
    if _proposals(copy.deepcopy(strategy), space, scenario, seed) != first:
        raise AssertionError(f"{strategy.name}: the same seed and results gave other proposals")
    again = copy.deepcopy(strategy)
    _proposals(again, space, scenario, seed + 1)
    if _proposals(again, space, scenario, seed) != first:
        raise AssertionError(f"{strategy.name}: start() must forget the previous search")
    result = create_study(scenario, space, copy.deepcopy(strategy), seed=seed, batch=4).run(budget=space.size)
    if not 1 <= result.evaluations <= space.size:
        raise AssertionError(f"{strategy.name}: a study of the {space.size} points made {result.evaluations} "
                             "evaluations")


def _proposals(strategy: Strategy, space: DesignSpace, scenario: Scenario, seed: int) -> list[list[float]]:
    """Three batches of 4 asked after ``start``, each point checked and told an outcome made from its values."""
    strategy.start(space, scenario, seed)
    out: list[list[float]] = []
    for _ in range(3):
        batch = strategy.ask_batch(4)
        if len(batch) > 4:
            raise AssertionError(f"{strategy.name}: ask_batch(4) gave {len(batch)} points")
        for point in batch:
            try:
                checked = space.check_point(point)
            except Exception as err:
                raise AssertionError(f"{strategy.name}: proposed {point!r}, not a point of the space: {err}") from None
            values = [float(checked[k]) for k in space.names]
            out.append(values)
            cost = 10.0 + sum(abs(v) for v in values)
            strategy.tell(checked, Outcome(1.0, -cost, cost, {}, int(cost), True, 1, 1, 0.0))
    return out


def check_engine(engine: Engine) -> None:
    """Raise AssertionError where ``engine`` breaks the engine contract (see the module docstring); the caller
    closes it.

    Example:
        >>> from mazeplan.tune.engines import LocalEngine
        >>> check_engine(LocalEngine(workers=1))
    """
    if not isinstance(engine, Engine):
        raise AssertionError(f"{type(engine).__name__} is not an Engine (name, workers, map, close)")
    if not (isinstance(engine.workers, int) and engine.workers >= 1):
        raise AssertionError(f"{engine.name}: workers must be a positive int, got {engine.workers!r}")
    items = list(range(-3 * engine.workers - 2, 3))
    if list(engine.map(_square, items)) != [i * i for i in items]:
        raise AssertionError(f"{engine.name}: map must return fn(item) for each item, in the items' order")
    if list(engine.map(_square, [])) != []:
        raise AssertionError(f"{engine.name}: map of no items must return []")
    from mazeplan.tune.strategies import make_strategy

    scenario = Scenario.default(_TUNE_MAZE)
    runs = [create_study(scenario, _TUNE_SPACE, make_strategy("random"), seed=3, batch=5, engine=e).run(budget=10)
            for e in (InlineEngine(), engine)]
    if _told(runs[0].trials) != _told(runs[1].trials):
        raise AssertionError(f"{engine.name}: a study's trials differ from an inline study's")


def _square(x: int) -> int:
    return x * x


def _told(trials: list[FrozenTrial]) -> list[tuple[int, str, float]]:
    return [(t.number, _TUNE_SPACE.key(t.point), t.outcome.expected_true_cost) for t in trials]
