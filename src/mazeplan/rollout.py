"""What a policy does on a maze: the greedy path, its exact outcome under a (true) world,
and seeded Monte-Carlo rollouts."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mazeplan.dynamics import Dynamics
from mazeplan.errors import MazeplanError
from mazeplan.limits import check_count
from mazeplan.maze import Cell, Maze
from mazeplan.mdp.grid import GridMDP
from mazeplan.rewards import RewardPolicy
from mazeplan.solve.evaluation import expected_moves, reach_probability


@dataclass(frozen=True)
class GridPath:
    """The path a policy traces when every move goes where intended.

    Attributes:
        cells: Cells visited, start first.
        actions: Action taken at each step (one fewer than cells).
        reached: Whether the path ends at the goal.
        reason: ``"goal"``, ``"loop"`` (a cell visited twice), ``"dead_end"`` (no action, or a
            move into a wall) or ``"max_steps"``.
        length: Sum of move lengths (1 straight, sqrt 2 diagonal).
        terrain_hits: Cells entered, by terrain name (free cells not counted).
    """

    cells: list[Cell]
    actions: list[int]
    reached: bool
    reason: str
    length: float
    terrain_hits: dict[str, int]

    @property
    def steps(self) -> int:
        """Number of moves."""
        return len(self.actions)


def greedy_path(mdp: GridMDP, policy: np.ndarray, start: Cell | None = None, max_steps: int | None = None) -> GridPath:
    """Follow ``policy`` from ``start`` (default: the maze's start) with intended moves only.

    Example:
        >>> from mazeplan import GridMDP, PolicyIteration, parse_text
        >>> mdp = GridMDP(parse_text("S.b\\n..G"), gamma=0.9)
        >>> greedy_path(mdp, PolicyIteration().solve(mdp).policy).cells
        [(0, 0), (0, 1), (1, 1), (1, 2)]
    """
    s = mdp.state_of(start or mdp.maze.start)
    goal = mdp.goal_state
    limit = mdp.n_states if max_steps is None else max_steps
    target, blocked = mdp.moves.target, mdp.moves.blocked
    states, actions = [s], list[int]()
    seen = {s}
    reason = "goal" if s == goal else "max_steps"
    while s != goal and len(actions) < limit:
        a = int(policy[s])
        if a < 0 or blocked[s, a]:
            reason = "dead_end"
            break
        s = int(target[s, a])
        actions.append(a)
        states.append(s)
        if s == goal:
            reason = "goal"
            break
        if s in seen:
            reason = "loop"
            break
        seen.add(s)
    return _traced(mdp, states, actions, reason)


def _traced(mdp: GridMDP, states: list[int], moves: list[int], reason: str) -> GridPath:
    """The :class:`GridPath` of ``states`` reached by ``moves``."""
    return path_of_cells(mdp.maze, mdp.dynamics, [mdp.cell_of(x) for x in states], moves, reason)


def path_of_cells(maze: Maze, dynamics: Dynamics, cells: list[Cell], moves: list[int], reason: str) -> GridPath:
    """The :class:`GridPath` of ``cells`` (start first) reached by ``moves`` on ``maze``, ending for ``reason``
    (``"goal"``, ``"loop"``, ...): its length and the terrain entered (O(the path)).

    Example:
        >>> from mazeplan import Dynamics, parse_text
        >>> path = path_of_cells(parse_text("SoG"), Dynamics(), [(0, 0), (0, 1), (0, 2)], [1, 1], "goal")
        >>> path.reached, path.length, path.terrain_hits
        (True, 2.0, {'oil': 1})
    """
    lengths = dynamics.lengths
    hits: dict[str, int] = {}
    for cell in cells[1:]:
        name = maze.terrain_name(cell)
        if name != "free":
            hits[name] = hits.get(name, 0) + 1
    return GridPath(cells, moves, reason == "goal", reason, float(sum(lengths[a] for a in moves)), hits)


def likely_path(mdp: GridMDP, policy: np.ndarray, start: Cell | None = None) -> GridPath | None:
    """The most likely trajectory of ``policy`` from ``start`` to the goal under the MDP's own dynamics
    (slips included; ``actions`` are the moves made), or None when the goal cannot be reached.

    A policy may aim into a wall so that a sure slip carries it on: its intended moves loop while every
    trajectory arrives. Found by Dijkstra on ``-log p`` of the policy's chain (a tiny cost per move
    breaks ties toward fewer moves).

    Example:
        >>> from mazeplan import Dynamics, GridMDP, PolicyIteration, parse_text
        >>> mdp = GridMDP(parse_text("S..G"), dynamics=Dynamics(slip={"free": 0.2}), gamma=0.9)
        >>> likely_path(mdp, PolicyIteration().solve(mdp).policy).cells
        [(0, 0), (0, 1), (0, 2), (0, 3)]
    """
    import scipy.sparse as sp
    from scipy.sparse.csgraph import dijkstra

    target, weights, _, _ = policy_chain(mdp, policy)
    n = mdp.n_states
    rows = np.repeat(np.arange(n), target.shape[1])
    moving = (weights.ravel() > 0) & (target.ravel() != rows)
    chain = sp.csr_matrix((weights.ravel()[moving], (rows[moving], target.ravel()[moving])), shape=(n, n))
    chain.sum_duplicates()
    chain.data = -np.log(np.minimum(chain.data, 1.0)) + 1e-12
    s0, goal = mdp.state_of(start or mdp.maze.start), mdp.goal_state
    _, came = dijkstra(chain, indices=s0, return_predecessors=True)
    if goal != s0 and came[goal] < 0:
        return None
    states = [goal]
    while states[-1] != s0:
        states.append(int(came[states[-1]]))
    states.reverse()
    moves = [int(np.argmax(np.where(target[x] == y, weights[x], -1.0))) for x, y in zip(states, states[1:])]
    return _traced(mdp, states, moves, "goal")


def traced_path(mdp: GridMDP, policy: np.ndarray, start: Cell | None = None) -> GridPath:
    """The path to show for ``policy``: the intended moves (:func:`greedy_path`) when they reach the goal,
    else the most likely trajectory (:func:`likely_path`) when one does, else the intended moves and where
    they stop.

    Example:
        >>> from mazeplan import Dynamics, GridMDP, PolicyIteration, parse_text
        >>> mdp = GridMDP(parse_text("#####\\n#S..#\\n#.#.#\\n#.ooG\\n#####"), dynamics=Dynamics(slip={"oil": 1.0}),
        ...               gamma=1.0)
        >>> policy = PolicyIteration().solve(mdp).policy
        >>> greedy_path(mdp, policy).reason, traced_path(mdp, policy).reached
        ('loop', True)
    """
    intended = greedy_path(mdp, policy, start)
    if intended.reached:
        return intended
    return likely_path(mdp, policy, start) or intended


@dataclass(frozen=True)
class Arrival:
    """Whether a policy arrives, from the exact evaluation of its Markov chain (no horizon).

    Attributes:
        success_probability: Probability of ever reaching the goal.
        expected_steps: Expected moves to the goal when it arrives surely (probability 1 within
            :data:`SURE`), else inf.
    """

    success_probability: float
    expected_steps: float

    @property
    def sure(self) -> bool:
        """The policy reaches the goal with probability 1 (within :data:`SURE`)."""
        return self.success_probability >= 1.0 - SURE


#: Tolerance on a success probability of 1.
SURE = 1e-9


def arrival(world: GridMDP, policy: np.ndarray, start: Cell | None = None) -> Arrival:
    """Success probability and expected moves of ``policy`` from ``start`` in ``world``: the absorbing
    chain solved exactly, block by block (:func:`mazeplan.solve.evaluation.expected_moves`, and
    :func:`~mazeplan.solve.evaluation.reach_probability` where it may not get there).

    Example:
        >>> from mazeplan import Dynamics, GridMDP, PolicyIteration, parse_text
        >>> mdp = GridMDP(parse_text("#####\\n#S..#\\n#.#.#\\n#.ooG\\n#####"), dynamics=Dynamics(slip={"oil": 1.0}),
        ...               gamma=1.0)
        >>> arrival(mdp, PolicyIteration().solve(mdp).policy).sure
        True
    """
    s0 = world.state_of(start or world.maze.start)
    if s0 == world.goal_state:
        return Arrival(1.0, 0.0)
    moves = float(expected_moves(world, policy)[s0])
    if np.isfinite(moves):  # it surely gets there
        return Arrival(1.0, moves)
    return Arrival(float(reach_probability(world, policy)[s0]), float("inf"))


def path_reward(mdp: GridMDP, path: GridPath, rewards: RewardPolicy | None = None,
                gamma: float | None = None) -> tuple[float, float]:
    """(undiscounted, discounted) reward accumulated along ``path`` under ``rewards``
    (default: the MDP's own) and ``gamma`` (default: the MDP's)."""
    g = mdp.gamma if gamma is None else gamma
    step_rewards = mdp.move_rewards(rewards)
    states = [mdp.state_of(c) for c in path.cells[:-1]]
    r = np.array([step_rewards[s, a] for s, a in zip(states, path.actions)])
    return float(r.sum()), float((r * g ** np.arange(r.size)).sum())


@dataclass(frozen=True)
class PolicyOutcome:
    """Exact outcome of a policy from the start, under a given world, within a step horizon.

    Attributes:
        success_probability: Probability of reaching the goal within ``horizon`` steps.
        expected_return: Expected reward accumulated within the horizon (discounted by ``gamma``).
        expected_steps: Expected number of moves until the goal or the horizon.
        expected_hits: Expected cells entered, by terrain name (free not counted).
        horizon: The step horizon.
    """

    success_probability: float
    expected_return: float
    expected_steps: float
    expected_hits: dict[str, float]
    horizon: int


def policy_chain(world: GridMDP,
                 policy: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, dict[str, np.ndarray]]:
    """The Markov chain of ``policy`` in ``world``: landing states [S, B], their probabilities
    [S, B] (zero rows where there is no action and at the goal), the expected reward of one move
    [S] and the expected entries per move into each terrain (free not counted) [S] by name."""
    live = np.flatnonzero(policy >= 0)
    weights = np.zeros((world.n_states, world.n_actions))
    weights[live] = world.outcome_probs[live, policy[live]]
    weights[world.goal_state] = 0.0
    step_reward = (weights * world.move_rewards()).sum(axis=1)
    entered = weights * ~world.moves.blocked
    terrain_of_target = world.maze.terrain[tuple(world.cells[world.moves.target].transpose(2, 0, 1))]
    names = world.maze.legend.names
    hit_rate = {names[t]: (entered * (terrain_of_target == t)).sum(axis=1)
                for t in np.unique(terrain_of_target) if names[t] != "free"}
    return world.moves.target, weights, step_reward, hit_rate


def policy_outcome(world: GridMDP, policy: np.ndarray, horizon: int, gamma: float = 1.0,
                   start: Cell | None = None) -> PolicyOutcome:
    """Exact success probability and expected return of ``policy`` in ``world`` within ``horizon``.

    ``world`` is the true model: its dynamics and reward policy may differ from the planner's,
    but its maze and connectivity must match the MDP the policy was planned on. Moves from a
    state with no action (-1) never happen: that probability mass stays put. The distribution
    is propagated exactly, move by move, over the states that hold mass
    (:func:`mazeplan._kernels.horizon.propagate`).

    Example:
        >>> from mazeplan import GridMDP, PolicyIteration, parse_text
        >>> mdp = GridMDP(parse_text("S..G"), gamma=0.9)
        >>> policy_outcome(mdp, PolicyIteration().solve(mdp).policy, horizon=10).success_probability
        1.0
    """
    from mazeplan._kernels import pick

    horizon = check_count("horizon", horizon)
    if policy.shape != (world.n_states,):
        raise MazeplanError(f"policy has {policy.shape[0]} states, the world has {world.n_states}")
    target, weights, step_reward, hit_rate = policy_chain(world, policy)
    names = list(hit_rate)
    rates = np.stack([hit_rate[n] for n in names], axis=1) if names else np.zeros((world.n_states, 0))
    s0 = world.state_of(start or world.maze.start)
    propagate = pick("horizon", world.n_states).propagate
    success, ret, steps, hits = propagate(target.astype(np.int64), weights, step_reward, np.ascontiguousarray(rates),
                                          policy >= 0, s0, world.goal_state, int(horizon), float(gamma))
    return PolicyOutcome(float(success), float(ret), float(steps), {n: float(h) for n, h in zip(names, hits)},
                         int(horizon))


@dataclass(frozen=True)
class Rollout:
    """One sampled trajectory: cells visited, reward accumulated, whether it reached the goal."""

    cells: list[Cell]
    total_reward: float
    reached: bool


def simulate(world: GridMDP, policy: np.ndarray, n: int, horizon: int, seed: int | np.random.Generator = 0,
             start: Cell | None = None) -> list[Rollout]:
    """``n`` seeded Monte-Carlo rollouts of ``policy`` in ``world`` (undiscounted reward).

    Example:
        >>> from mazeplan import GridMDP, PolicyIteration, parse_text
        >>> mdp = GridMDP(parse_text("S..G"), gamma=0.9)
        >>> [r.reached for r in simulate(mdp, PolicyIteration().solve(mdp).policy, n=2, horizon=10)]
        [True, True]
    """
    n, horizon = check_count("number of rollouts", n), check_count("horizon", horizon)
    rng = np.random.default_rng(seed)
    rewards = world.move_rewards()
    target, goal = world.moves.target, world.goal_state
    s0 = world.state_of(start or world.maze.start)
    out = []
    for _ in range(n):
        s, total, states = s0, 0.0, [s0]
        for _ in range(horizon):
            if s == goal or policy[s] < 0:
                break
            b = int(rng.choice(world.n_actions, p=world.outcome_probs[s, policy[s]]))
            total += rewards[s, b]
            s = int(target[s, b])
            states.append(s)
        out.append(Rollout([world.cell_of(x) for x in states], total, s == goal))
    return out


def world_like(mdp: GridMDP, dynamics: Dynamics | None = None, rewards: RewardPolicy | None = None) -> GridMDP:
    """The same maze under other dynamics and/or rewards (the connectivity must stay)."""
    dyn = dynamics or mdp.dynamics
    if dyn.connectivity != mdp.dynamics.connectivity:
        raise MazeplanError("the true world must have the planner's connectivity")
    return GridMDP(mdp.maze, rewards or mdp.rewards, dyn, mdp.gamma)
