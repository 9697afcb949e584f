"""Textbook values: Sutton & Barto, Reinforcement Learning (2nd ed.), Examples 4.1 and 3.8."""

from __future__ import annotations

import numpy as np
import pytest

from mazeplan import ModifiedPolicyIteration, PolicyIteration, TabularMDP, ValueIteration, evaluate_policy

MOVES = ((-1, 0), (0, 1), (1, 0), (0, -1))


def gridworld_4x4() -> TabularMDP:
    """Example 4.1: 4x4 grid, terminal corners, reward -1 on every transition, gamma = 1."""
    n = 4
    P = np.zeros((4, n * n, n * n))
    R = np.full((n * n, 4), -1.0)
    for s in range(n * n):
        r, c = divmod(s, n)
        for a, (dr, dc) in enumerate(MOVES):
            rr, cc = r + dr, c + dc
            P[a, s, rr * n + cc if 0 <= rr < n and 0 <= cc < n else s] = 1.0
    terminal = np.zeros(n * n, dtype=bool)
    terminal[[0, n * n - 1]] = True
    return TabularMDP(P, R, 1.0, terminal=terminal)


# Figure 4.1, k = infinity.
RANDOM_POLICY_4X4 = np.array([[0, -14, -20, -22], [-14, -18, -20, -20], [-20, -20, -18, -14], [-22, -20, -14, 0]])


@pytest.mark.parametrize("method", ["exact", "iterative"])
def test_example_4_1_random_policy_values(method):
    mdp = gridworld_4x4()
    random_policy = np.full((16, 4), 0.25)
    values = evaluate_policy(mdp, random_policy, method=method, theta=1e-12)
    np.testing.assert_allclose(values.reshape(4, 4), RANDOM_POLICY_4X4, atol=1e-6)


def test_example_4_1_optimal_values_are_minus_steps():
    sol = PolicyIteration(evaluation="exact").solve(gridworld_4x4())
    steps = np.array([[min(r + c, 6 - r - c) for c in range(4)] for r in range(4)])
    np.testing.assert_allclose(sol.values.reshape(4, 4), -steps, atol=1e-9)


def gridworld_5x5() -> TabularMDP:
    """Example 3.8: A -> A' with +10, B -> B' with +5, off-grid -1, gamma = 0.9 (continuing task)."""
    n = 5
    P = np.zeros((4, n * n, n * n))
    R = np.zeros((n * n, 4))
    for s in range(n * n):
        r, c = divmod(s, n)
        for a, (dr, dc) in enumerate(MOVES):
            if (r, c) == (0, 1):
                P[a, s, 4 * n + 1], R[s, a] = 1.0, 10.0
            elif (r, c) == (0, 3):
                P[a, s, 2 * n + 3], R[s, a] = 1.0, 5.0
            elif 0 <= r + dr < n and 0 <= c + dc < n:
                P[a, s, (r + dr) * n + c + dc] = 1.0
            else:
                P[a, s, s], R[s, a] = 1.0, -1.0
    return TabularMDP(P, R, 0.9)


# Figure 3.5 (middle): v*, printed to one decimal.
OPTIMAL_5X5 = np.array([
    [22.0, 24.4, 22.0, 19.4, 17.5],
    [19.8, 22.0, 19.8, 17.8, 16.0],
    [17.8, 19.8, 17.8, 16.0, 14.4],
    [16.0, 17.8, 16.0, 14.4, 13.0],
    [14.4, 16.0, 14.4, 13.0, 11.7],
])
# Figure 3.2 (right): the equiprobable random policy.
RANDOM_5X5 = np.array([
    [3.3, 8.8, 4.4, 5.3, 1.5],
    [1.5, 3.0, 2.3, 1.9, 0.5],
    [0.1, 0.7, 0.7, 0.4, -0.4],
    [-1.0, -0.4, -0.4, -0.6, -1.2],
    [-1.9, -1.3, -1.2, -1.4, -2.0],
])


@pytest.mark.parametrize("solver", [PolicyIteration(evaluation="exact"), PolicyIteration(theta=1e-10),
                                    ValueIteration(theta=1e-10), ModifiedPolicyIteration(theta=1e-10)])
def test_example_3_8_optimal_values(solver):
    sol = solver.solve(gridworld_5x5())
    np.testing.assert_allclose(sol.values.reshape(5, 5), OPTIMAL_5X5, atol=0.05 + 1e-9)
    assert sol.values[1] == pytest.approx(10 / (1 - 0.9**5), abs=1e-6)  # closed form: A every 5 steps


def test_example_3_8_random_policy_values():
    values = evaluate_policy(gridworld_5x5(), np.full((25, 4), 0.25))
    np.testing.assert_allclose(values.reshape(5, 5), RANDOM_5X5, atol=0.05 + 1e-9)
