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
    ValueIteration,
    parse_text,
)

SOLVERS = [PolicyIteration(evaluation="exact"), PolicyIteration(theta=1e-12), ValueIteration(tol=1e-12),
           ModifiedPolicyIteration(tol=1e-12)]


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
