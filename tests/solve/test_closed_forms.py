"""Closed-form values of corridors, computed independently of the solvers."""

from __future__ import annotations

import numpy as np
import pytest

from mazeplan import (
    Dynamics,
    GridMDP,
    ModifiedPolicyIteration,
    PolicyIteration,
    RewardPolicy,
    TabularMDP,
    ValueIteration,
    parse_text,
)

SOLVERS = [PolicyIteration(evaluation="exact"), PolicyIteration(theta=1e-12), ValueIteration(theta=1e-12),
           ModifiedPolicyIteration(theta=1e-12)]


@pytest.mark.parametrize("solver", SOLVERS)
@pytest.mark.parametrize("gamma", [0.5, 0.9, 0.99, 1.0])
@pytest.mark.parametrize("connectivity", [4, 8])
def test_deterministic_corridor(solver, gamma, connectivity):
    n, step, goal = 12, -1.0, 50.0
    mdp = GridMDP(parse_text("S" + "." * (n - 2) + "G"), RewardPolicy(step=step, goal=goal),
                  Dynamics.deterministic(connectivity), gamma)
    values = solver.solve(mdp).values
    d = np.arange(n - 1, -1, -1.0)  # distance to the goal
    geometric = d if gamma == 1.0 else (1 - gamma**d) / (1 - gamma)
    expected = step * geometric + np.where(d > 0, gamma ** (d - 1), 0.0) * goal
    np.testing.assert_allclose(values, expected, atol=1e-8)


@pytest.mark.parametrize("solver", SOLVERS)
@pytest.mark.parametrize("gamma", [0.9, 1.0])
def test_slippery_corridor(solver, gamma):
    """On an oil corridor a slip bumps the side walls: V(d) = [(1-p)(r + g V(d-1)) + p (r + wb)] / (1 - p g)."""
    n, p, step, goal, wb = 10, 0.3, -1.0, 20.0, -2.0
    rewards = RewardPolicy(step=step, goal=goal, wall_bump=wb, penalty={"oil": 0.0})
    mdp = GridMDP(parse_text("S" + "o" * (n - 2) + "G"), rewards, Dynamics(slip={"oil": p, "free": p}), gamma)
    expected = [0.0]
    for d in range(1, n):
        enter = step + (goal if d == 1 else 0.0)
        expected.append(((1 - p) * (enter + gamma * expected[-1]) + p * (step + wb)) / (1 - p * gamma))
    np.testing.assert_allclose(solver.solve(mdp).values, expected[::-1], atol=1e-7)


def test_mpi_stops_when_two_actions_are_nearly_tied_at_large_values() -> None:
    """Action 1 beats action 0 by 5e-7: inside the relative tie margin (1e-9 * 1000), above tol. Started
    on action 0, MPI must still switch, or its Bellman residual stays at 5e-7 > tol forever."""
    p = np.zeros((2, 2, 2))
    p[:, :, 1] = 1.0  # both actions end in the terminal state 1
    reward = np.array([[-1000.0, -1000.0 + 5e-7], [0.0, 0.0]])
    mdp = TabularMDP(p, reward, 0.9, terminal=np.array([False, True]))
    sol = ModifiedPolicyIteration(theta=1e-8, max_iter=50).solve(mdp, initial_policy=np.array([0, 0]))
    assert sol.converged and sol.policy[0] == 1
    assert sol.values[0] == pytest.approx(-1000.0 + 5e-7, abs=1e-9)
