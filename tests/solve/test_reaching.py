"""solve.evaluation.reach_probability and expected_moves against the gambler's-ruin closed forms (a fair walk)."""

from __future__ import annotations

import numpy as np
import pytest

from mazeplan import TabularMDP
from mazeplan.solve.evaluation import expected_moves, reach_probability

N = 10


def _walk(terminal: list[int]) -> TabularMDP:
    """One action: a step left or right with probability 1/2 each; the ends stay put."""
    p = np.zeros((1, N + 1, N + 1))
    for k in range(1, N):
        p[0, k, k - 1] = p[0, k, k + 1] = 0.5
    p[0, 0, 0] = p[0, N, N] = 1.0
    mark = np.zeros(N + 1, dtype=bool)
    mark[terminal] = True
    return TabularMDP(p, np.zeros((N + 1, 1)), 1.0, terminal=mark)


def test_both_ends_terminal_the_walk_ends_surely_in_k_times_n_minus_k_moves() -> None:
    walk, policy = _walk([0, N]), np.zeros(N + 1, dtype=np.int64)
    probability, moves = reach_probability(walk, policy), expected_moves(walk, policy)
    k = np.arange(N + 1)
    np.testing.assert_array_equal(probability, 1.0)
    np.testing.assert_allclose(moves, k * (N - k), rtol=1e-12)


@pytest.mark.parametrize("stop", ["no action", "a closed loop"])
def test_one_end_a_trap_the_other_is_reached_with_probability_k_over_n(stop: str) -> None:
    policy = np.zeros(N + 1, dtype=np.int64)
    if stop == "no action":
        policy[0] = -1
    probability, moves = reach_probability(_walk([N]), policy), expected_moves(_walk([N]), policy)
    np.testing.assert_allclose(probability, np.arange(N + 1) / N, atol=1e-12)
    assert moves[N] == 0.0 and np.isinf(moves[:N]).all()
