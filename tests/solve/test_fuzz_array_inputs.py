"""Hypothesis fuzzing of the Python API's array inputs (TabularMDP, a solver's initial policy and values,
solve_batch's discounts): any array solves or raises mazeplan's own error (one line); never another exception.
``MAZEPLAN_FUZZ_EXAMPLES`` scales the number of examples (default 150).
"""

from __future__ import annotations

import os
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from hangs import alarm
from mazeplan import MazeplanError

EXAMPLES = int(os.environ.get("MAZEPLAN_FUZZ_EXAMPLES", "150"))
FUZZ = settings(max_examples=EXAMPLES, deadline=None, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])

DTYPES = st.sampled_from([np.float64, np.float32, np.int64, np.bool_, np.complex128, np.uint8])


def any_array(shape):
    return st.one_of(hnp.arrays(DTYPES, shape, elements=None),
                     st.sampled_from([None, "x", [1, [2, 3]], {"a": 1}, np.array(["a", "b"]), 3.0, np.float32(0.9)]))


@st.composite
def array_inputs(draw):
    s, a = draw(st.integers(1, 4)), draw(st.integers(1, 3))
    shape = st.sampled_from([(a, s, s), (s, a), (s,), (a, s), (0,), (a, s + 1, s), ()])
    p = np.abs(draw(hnp.arrays(np.float64, (a, s, s), elements=st.floats(0, 1)))) + 1e-3
    p /= p.sum(axis=2, keepdims=True)
    transitions = p if draw(st.booleans()) else draw(any_array(draw(shape)))
    rewards = draw(hnp.arrays(np.float64, (s, a), elements=st.floats(-3, 0))) if draw(st.booleans()) \
        else draw(any_array(draw(shape)))
    terminal = None if draw(st.booleans()) else draw(any_array(draw(shape)))
    return transitions, rewards, terminal, draw(any_array(draw(shape))), draw(any_array(draw(shape))), \
        draw(st.one_of(st.floats(0.5, 0.99), any_array(draw(shape))))


@pytest.fixture(scope="module")
def compiled():
    """The solvers' kernels compiled before the alarms start (a first compile takes tens of seconds)."""
    from mazeplan import PolicyIteration, TabularMDP, ValueIteration
    from mazeplan.solve.batch import solve_batch

    p = np.array([[[0.5, 0.5], [0.0, 1.0]], [[1.0, 0.0], [0.0, 1.0]]])
    for terminal in (None, np.array([False, True])):
        mdp = TabularMDP(p, np.array([[-1.0, -2.0], [0.0, 0.0]]), gamma=0.9, terminal=terminal)
        ValueIteration().solve(mdp, initial_values=np.zeros(2))
        PolicyIteration().solve(mdp, initial_policy=np.zeros(2, dtype=int))
        solve_batch(mdp, gammas=[0.5, 0.9])


@FUZZ
@given(inputs=array_inputs())
def test_fuzz_array_inputs_solve_or_raise_one_line(compiled, inputs):
    """TabularMDP's transitions, rewards and terminal; a solver's initial_policy and initial_values;
    solve_batch's gammas: any array (any dtype, shape, NaN or inf) solves or is mazeplan's own error."""
    from mazeplan import PolicyIteration, TabularMDP, ValueIteration
    from mazeplan.solve.batch import solve_batch

    transitions, rewards, terminal, policy, values, gammas = inputs
    with alarm(20), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            mdp = TabularMDP(transitions, rewards, gamma=0.9, terminal=terminal)
        except MazeplanError as err:
            assert "\n" not in str(err)
            return
        for call in (lambda: ValueIteration().solve(mdp, initial_values=values),
                     lambda: PolicyIteration().solve(mdp, initial_policy=policy),
                     lambda: solve_batch(mdp, gammas=gammas)):
            try:
                solutions = call()
            except MazeplanError as err:
                assert "\n" not in str(err)
                continue
            for sol in solutions if isinstance(solutions, list) else [solutions]:
                assert sol.values.shape == (mdp.n_states,)
