"""TabularMDP's array inputs: every shape that holds no MDP is one clear error."""

from __future__ import annotations

import numpy as np
import pytest

from mazeplan import MazeplanError, TabularMDP


@pytest.mark.parametrize("transitions, message", [
    (np.zeros((0, 3, 3)), "at least one action"),  # was an IndexError
    ([], "at least one action"),
    (np.zeros((1, 0, 0)), "at least one state"),
    (np.ones((2, 3, 4)), r"shape \[A, S, S\]"),
])
def test_no_actions_or_no_states_is_a_clear_error(transitions, message):
    with pytest.raises(MazeplanError, match=message):
        TabularMDP(transitions, np.zeros((3, 1)), 0.9)


@pytest.mark.parametrize("gamma", ["0.9", True, None, [0.9]])
def test_gamma_must_be_a_number(gamma):
    with pytest.raises(MazeplanError, match="gamma must be a number"):
        TabularMDP(np.ones((1, 1, 1)), np.zeros((1, 1)), gamma)
