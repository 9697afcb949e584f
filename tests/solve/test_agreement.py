"""Solver agreement on generated mazes: PI = VI = MPI = exact evaluation, bounds, greediness."""

from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from mazeplan import (
    Dynamics,
    GridMDP,
    Maze,
    ModifiedPolicyIteration,
    PolicyIteration,
    RewardPolicy,
    ValueIteration,
    evaluate_policy,
)
from mazeplan._kernels.bellman_np import q_values


@st.composite
def mazes(draw):
    rows, cols = draw(st.integers(2, 7)), draw(st.integers(2, 7))
    codes = draw(st.lists(st.sampled_from([0, 0, 0, 1, 2, 3]), min_size=rows * cols, max_size=rows * cols))
    grid = np.array(codes, dtype=np.int8).reshape(rows, cols)
    cells = [(r, c) for r in range(rows) for c in range(cols)]
    start, goal = draw(st.sampled_from(cells)), draw(st.sampled_from(cells))
    grid[start] = grid[goal] = 0
    return Maze(grid, start, goal)


@st.composite
def problems(draw):
    maze = draw(mazes())
    slip = draw(st.sampled_from([0.0, 0.1, 0.4]))
    dynamics = Dynamics(connectivity=draw(st.sampled_from([4, 8])), slip={"oil": slip, "free": slip / 2},
                        slip_model=draw(st.sampled_from(["sideways", "uniform"])))
    rewards = RewardPolicy(step=-1.0, goal=draw(st.sampled_from([0.0, 10.0])), wall_bump=-1.0,
                           penalty={"speed_bump": -draw(st.integers(0, 10)), "oil": -draw(st.integers(0, 5))})
    gamma = draw(st.sampled_from([0.5, 0.9, 0.99, 1.0]))
    return GridMDP(maze, rewards, dynamics, gamma)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(problems())
def test_solvers_agree(mdp):
    tol = 1e-6 * (1 if mdp.gamma == 1.0 else 1 / (1 - mdp.gamma))
    exact = PolicyIteration(evaluation="exact").solve(mdp)
    others = [PolicyIteration(theta=1e-11).solve(mdp), ValueIteration(theta=1e-11).solve(mdp),
              ModifiedPolicyIteration(theta=1e-11).solve(mdp)]
    finite = np.isfinite(exact.values)
    for sol in others:
        assert sol.converged
        np.testing.assert_array_equal(np.isfinite(sol.values), finite)
        np.testing.assert_allclose(sol.values[finite], exact.values[finite], atol=tol, rtol=1e-9)
    if finite[mdp.start_state] and mdp.start_state != mdp.goal_state:
        evaluated = evaluate_policy(mdp, np.where(exact.policy < 0, 0, exact.policy))
        np.testing.assert_allclose(evaluated[finite], exact.values[finite], atol=1e-7)


@settings(max_examples=60, deadline=None)
@given(problems())
def test_values_within_bounds_and_policy_greedy(mdp):
    sol = PolicyIteration(evaluation="exact").solve(mdp)
    compact = mdp.compact()
    live = np.flatnonzero(np.isfinite(sol.values) & ~compact.terminal)
    if mdp.gamma < 1.0:
        r_min, r_max = compact.reward.min(), compact.reward.max()
        assert np.all(sol.values >= r_min / (1 - mdp.gamma) - 1e-9)
        assert np.all(sol.values <= max(r_max, 0.0) / (1 - mdp.gamma) + 1e-9)
    q = q_values(compact, np.where(np.isfinite(sol.values), sol.values, -1e300))
    chosen = q[live, sol.policy[live]]
    assert np.all(chosen >= q[live].max(axis=1) - 1e-7 * np.maximum(1, np.abs(chosen)))
    assert np.all(sol.policy[compact.terminal] == -1)


def test_unreachable_states_are_minus_infinity_at_gamma_one():
    grid = np.zeros((3, 5), dtype=np.int8)
    grid[:, 2] = 1  # a wall splits the map
    mdp = GridMDP(Maze(grid, (0, 0), (0, 1)), RewardPolicy(goal=0.0), Dynamics(), 1.0)
    for solver in (PolicyIteration(), PolicyIteration(evaluation="exact"), ValueIteration(), ModifiedPolicyIteration()):
        sol = solver.solve(mdp)
        right = mdp.to_grid(sol.values)[:, 3:]
        assert np.all(np.isneginf(right))
        assert np.all(mdp.to_grid(sol.unreachable.astype(float))[:, 3:] == 1)
        assert np.all(np.isfinite(mdp.to_grid(sol.values)[:, :2]))
