"""Paths and outcomes: greedy path metrics, exact outcome against Monte Carlo and closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.sparse as sp

from mazeplan import Dynamics, GridMDP, MazeplanError, PolicyIteration, RewardPolicy, parse_text
from mazeplan._kernels.horizon_np import MOVING_EPS
from mazeplan.planning import plan
from mazeplan.rollout import greedy_path, path_reward, policy_outcome, simulate, world_like

LANES = "#######\n#S.b.G#\n#.###.#\n#.....#\n#######\n"


def test_high_penalty_takes_the_detour_low_penalty_the_bump():
    maze = parse_text(LANES)
    low = plan(maze, RewardPolicy.low_penalty(), Dynamics.deterministic(), 1.0)
    high = plan(maze, RewardPolicy.high_penalty(), Dynamics.deterministic(), 1.0)
    assert low.path.steps == 4 and low.path.terrain_hits == {"speed_bump": 1}
    assert high.path.steps == 8 and high.path.terrain_hits == {}
    # reward along the low-penalty path: 4 steps of -1, a bump of -2, the goal +200
    assert low.accumulated_reward() == pytest.approx(-4 - 2 + 200)
    # the same path judged by the high-penalty policy
    assert path_reward(low.mdp, low.path, RewardPolicy.high_penalty())[0] == pytest.approx(-4 - 10 + 200)
    near = plan(maze, RewardPolicy.high_penalty(), Dynamics.deterministic(), 0.9)  # near-sighted: the bump again
    assert near.path.terrain_hits == {"speed_bump": 1}
    disc = sum(-(0.9**t) for t in range(4)) - 10 * 0.9 + 200 * 0.9**3
    assert near.accumulated_reward(discounted=True) == pytest.approx(disc)


def test_diagonal_path_length():
    p = plan(parse_text("S..\n...\n..G"), RewardPolicy(goal=0.0), Dynamics.deterministic(8), 1.0)
    assert p.path.steps == 2 and p.path.length == pytest.approx(2 * math.sqrt(2))


def test_loop_and_dead_end_are_detected():
    mdp = GridMDP(parse_text("S..G"), gamma=0.9)
    assert greedy_path(mdp, np.array([1, 3, 1, -1])).reason == "loop"
    assert greedy_path(mdp, np.array([0, 1, 1, -1])).reason == "dead_end"  # up from the start hits the border
    assert greedy_path(mdp, np.array([1, 1, 1, -1])).reached


def test_exact_outcome_of_slippery_corridor_matches_closed_form():
    p, horizon = 0.3, 6
    world = GridMDP(parse_text("S..G"), RewardPolicy(goal=0.0, wall_bump=0.0),
                    Dynamics(slip={"free": p}), gamma=1.0)
    policy = np.array([1, 1, 1, -1])
    out = policy_outcome(world, policy, horizon)
    # 3 forward moves needed; success = P(at least 3 successes in 6 Bernoulli(0.7) trials)
    success = sum(math.comb(horizon, k) * (1 - p) ** k * p ** (horizon - k) for k in range(3, horizon + 1))
    assert out.success_probability == pytest.approx(success, abs=1e-12)
    assert out.expected_return == pytest.approx(-out.expected_steps)


def test_exact_outcome_agrees_with_monte_carlo():
    maze = parse_text("S.o.\n.oo.\n...G\n")
    planned = plan(maze, RewardPolicy.high_penalty(), Dynamics.deterministic(), 0.95)
    world = world_like(planned.mdp, Dynamics(slip={"oil": 0.4}), RewardPolicy(goal=0.0))
    out = policy_outcome(world, planned.solution.policy, horizon=30)
    runs = simulate(world, planned.solution.policy, n=4000, horizon=30, seed=7)
    returns = np.array([r.total_reward for r in runs])
    assert abs(returns.mean() - out.expected_return) < 4 * returns.std() / math.sqrt(len(runs)) + 1e-9
    assert abs(np.mean([r.reached for r in runs]) - out.success_probability) < 0.02
    assert simulate(world, planned.solution.policy, n=5, horizon=30, seed=7)[0].cells == runs[0].cells


def test_outcome_errors():
    mdp = GridMDP(parse_text("S.G"), gamma=0.9)
    with pytest.raises(MazeplanError, match="horizon must be a positive"):
        policy_outcome(mdp, np.zeros(3, dtype=int), horizon=0)
    with pytest.raises(MazeplanError, match="number of rollouts must be a positive whole number, got -1"):
        simulate(mdp, np.zeros(3, dtype=int), n=-1, horizon=5)
    with pytest.raises(MazeplanError, match="horizon must be a positive whole number, got nan"):
        simulate(mdp, np.zeros(3, dtype=int), n=1, horizon=float("nan"))
    with pytest.raises(MazeplanError, match="connectivity"):
        world_like(mdp, Dynamics(connectivity=8))


def test_unreachable_goal_is_a_clear_error():
    with pytest.raises(MazeplanError, match=r"goal \(0, 3\) cannot be reached from the start \(0, 0\)"):
        plan(parse_text("S.#G"), gamma=1.0)
    with pytest.raises(MazeplanError, match="cannot be reached"):
        plan(parse_text("S.#G"), gamma=0.9, solver=PolicyIteration(evaluation="exact"))


def _propagate_reference(target: np.ndarray, weight: np.ndarray, step_reward: np.ndarray, hit_rate: np.ndarray,
                        live: np.ndarray, start: int, goal: int, horizon: int,
                        gamma: float) -> tuple[float, float, float, np.ndarray]:
    """The propagation as one sparse product over all states per move (the kernel visits only the mass)."""
    n = target.shape[0]
    rows = np.repeat(np.arange(n), target.shape[1])
    moved = sp.csr_matrix((weight.ravel(), (rows, target.ravel())), shape=(n, n)).T.tocsr()
    hits = np.zeros(hit_rate.shape[1])
    if start == goal:
        return 1.0, 0.0, 0.0, hits
    dist = np.zeros(n)
    dist[start] = 1.0
    success = ret = steps = 0.0
    discount = 1.0
    for _ in range(int(horizon)):
        moving = float(dist[live].sum())
        if moving <= MOVING_EPS:
            break
        ret += discount * float(dist[live] @ step_reward[live])
        steps += moving
        hits += dist[live] @ hit_rate[live]
        dist = moved @ np.where(live, dist, 0.0) + np.where(live, 0.0, dist)
        success += float(dist[goal])
        dist[goal] = 0.0
        discount *= gamma
    return min(success, 1.0), ret, steps, hits


@pytest.mark.parametrize("twin", ["mazeplan._kernels.horizon", "mazeplan._kernels.horizon_np"])
@pytest.mark.parametrize("seed", range(6))
def test_propagation_matches_a_sparse_product(seed, twin):
    """The compiled kernel and its numpy twin against the whole-vector scipy.sparse propagation."""
    import importlib

    from mazeplan.generate import multi_modal
    from mazeplan.rollout import policy_chain

    propagate = importlib.import_module(twin).propagate

    maze = multi_modal(12, 14, seed=seed, bump_fraction=0.15, oil_fraction=0.2)
    world = GridMDP(maze, RewardPolicy(goal=3.0, wall_bump=-2.0, penalty={"speed_bump": -5.0}),
                    Dynamics(slip={"oil": 0.1 + 0.1 * seed, "speed_bump": 0.05}, slip_model="uniform"), gamma=1.0)
    rng = np.random.default_rng(seed)
    policy = rng.integers(0, 4, size=world.n_states)
    policy[rng.random(world.n_states) < 0.1] = -1  # some states without an action keep their mass
    target, weights, step_reward, hit_rate = policy_chain(world, policy)
    rates = np.stack(list(hit_rate.values()), axis=1)
    args = (target.astype(np.int64), weights, step_reward, rates, policy >= 0, world.start_state, world.goal_state)
    for horizon, gamma in ((1, 1.0), (7, 0.9), (200, 1.0)):
        got, want = propagate(*args, horizon, gamma), _propagate_reference(*args, horizon, gamma)
        np.testing.assert_allclose(got[:3], want[:3], rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(got[3], want[3], rtol=1e-10, atol=1e-12)


SLIPS_ON = "#####\n#S..#\n#.#.#\n#.ooG\n#####"  # issue 20: sure slips on oil; the intended moves loop


def _chain(mdp: GridMDP, policy: np.ndarray) -> np.ndarray:
    """The policy's transition matrix [S, S], written out here from the MDP's outcome table (goal and
    states without an action absorb)."""
    p = np.zeros((mdp.n_states, mdp.n_states))
    for s in range(mdp.n_states):
        if s == mdp.goal_state or policy[s] < 0:
            p[s, s] = 1.0
            continue
        for b in range(mdp.n_actions):
            p[s, mdp.moves.target[s, b]] += mdp.outcome_probs[s, policy[s], b]
    return p


@pytest.mark.parametrize(("text", "slip", "cut"), [(SLIPS_ON, {"oil": 1.0}, None), (SLIPS_ON, {"oil": 0.7}, None),
                                                  ("S...\n....\n...G", {"free": 0.4}, (1, 1))])
def test_arrival_and_the_most_likely_trajectory_against_numpy(text, slip, cut):
    from mazeplan.rollout import arrival, likely_path, traced_path

    mdp = GridMDP(parse_text(text), dynamics=Dynamics(slip=slip), gamma=1.0)
    policy = PolicyIteration.fast().solve(mdp).policy
    if cut is not None:
        policy[mdp.state_of(cut)] = -1  # a cell where the robot stops: some trajectories never arrive
    p, goal, s0 = _chain(mdp, policy), mdp.goal_state, mdp.start_state
    # absorption by the fundamental matrix: iterate the distribution until nothing moves
    dist = np.zeros(mdp.n_states)
    dist[s0] = 1.0
    moves = 0.0
    for _ in range(20_000):
        moving = dist.copy()
        moving[goal] = 0.0
        if cut is not None:
            moving[mdp.state_of(cut)] = 0.0
        moves += moving.sum()
        dist = dist @ p
    got = arrival(mdp, policy)
    assert got.success_probability == pytest.approx(dist[goal], abs=1e-9)
    if cut is None:
        assert got.sure and got.expected_steps == pytest.approx(moves, rel=1e-9)
    else:
        assert 0 < got.success_probability < 1 and not got.sure and math.isinf(got.expected_steps)
    # the most likely trajectory: max-product path by Bellman-Ford on log probabilities
    logp = np.where(p > 0, np.log(np.where(p > 0, p, 1.0)), -np.inf)
    np.fill_diagonal(logp, -np.inf)
    best = np.full(mdp.n_states, -np.inf)
    best[goal] = 0.0
    for _ in range(mdp.n_states):
        best = np.maximum(best, (logp + best[None, :]).max(axis=1))
        best[goal] = 0.0
    path = likely_path(mdp, policy)
    states = [mdp.state_of(c) for c in path.cells]
    assert states[0] == s0 and states[-1] == goal and path.reached
    assert sum(logp[x, y] for x, y in zip(states, states[1:])) == pytest.approx(best[s0], abs=1e-9)
    if slip == {"oil": 1.0}:
        assert not greedy_path(mdp, policy).reached and traced_path(mdp, policy) == path


def test_tune_reports_the_path_the_dynamics_make():
    from mazeplan.tune.scenario import Design, Scenario

    maze = parse_text(SLIPS_ON)
    scenario = Scenario(maze, true_dynamics=Dynamics(slip={"oil": 1.0}))
    outcome = scenario.evaluate(Design(RewardPolicy(), 1.0, dynamics=Dynamics(slip={"oil": 1.0})))
    assert outcome.reached and outcome.path_steps == 5
