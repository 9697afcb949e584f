"""Warm starts (a given policy or values) never change the answer, only the work."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from mazeplan import Dynamics, GridMDP, Maze, ModifiedPolicyIteration, PolicyIteration, RewardPolicy, ValueIteration

from .strategies import grid_mdps

SOLVERS = [PolicyIteration(evaluation="exact", order="goal"), PolicyIteration(theta=1e-10),
           PolicyIteration(theta=1e-10, order="goal"), ValueIteration(theta=1e-10),
           ModifiedPolicyIteration(theta=1e-10)]


def _bound(mdp: GridMDP, tol: float) -> float:
    return 1e-6 if mdp.gamma == 1.0 else max(1e-6, 50 * tol / (1 - mdp.gamma))


def _oil_maze() -> GridMDP:
    """A maze on which modified PI from noisy start values once met a policy that bumps into a wall
    for ever (gamma = 1): its solved self-loop gave -inf, which spread to every state."""
    terrain = np.array([[0, 0, 0, 0, 2, 3, 1], [1, 0, 3, 2, 0, 3, 0], [1, 0, 3, 0, 0, 0, 0], [0, 1, 1, 1, 0, 3, 3],
                        [1, 1, 1, 0, 0, 1, 0], [0, 0, 3, 3, 0, 1, 0]], dtype=np.int8)
    return GridMDP(Maze(terrain, (0, 0), (5, 6)), RewardPolicy(penalty={"speed_bump": 0, "oil": 0}, goal=0.0),
                   Dynamics(slip={"free": 0.0, "oil": 0.3}, deterministic_all=True), 1.0)


@settings(max_examples=30, deadline=None)
@given(grid_mdps(gammas=(0.9, 0.99, 1.0)), st.sampled_from(range(len(SOLVERS))), st.integers(0, 999))
@example(_oil_maze(), 4, 1)
def test_warm_start_gives_the_same_values(mdp: GridMDP, which: int, seed: int) -> None:
    solver = SOLVERS[which]
    cold = PolicyIteration(evaluation="exact", order="goal").solve(mdp)
    rng = np.random.default_rng(seed)
    policy = rng.integers(0, mdp.n_actions, size=mdp.n_states)  # arbitrary, maybe improper
    values = np.where(np.isfinite(cold.values), cold.values + rng.normal(size=mdp.n_states), 0.0)
    for kwargs in ({"initial_policy": policy}, {"initial_values": values},
                   {"initial_policy": cold.policy, "initial_values": cold.values}):
        warm = solver.solve(mdp, **kwargs)
        fin = np.isfinite(cold.values)
        assert (np.isfinite(warm.values) == fin).all()
        np.testing.assert_allclose(warm.values[fin], cold.values[fin], atol=_bound(mdp, 1e-10))
        assert warm.converged


@pytest.mark.parametrize("solver", SOLVERS, ids=lambda s: s.name)
def test_warm_start_from_the_answer_is_cheap(solver) -> None:  # type: ignore[no-untyped-def]
    from mazeplan import parse_text

    mdp = GridMDP(parse_text("S...#....\n.##.#.##.\n.#.....#.\n...#.#..G"), gamma=0.95)
    cold = solver.solve(mdp)
    warm = solver.solve(mdp, initial_policy=cold.policy, initial_values=cold.values)
    np.testing.assert_allclose(warm.values, cold.values, atol=1e-6)
    assert warm.iterations <= cold.iterations


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
@pytest.mark.parametrize("solver", SOLVERS, ids=lambda s: s.name)
def test_start_values_that_are_not_finite_are_refused(solver, bad) -> None:  # type: ignore[no-untyped-def]
    from mazeplan import MazeplanError, parse_text
    from mazeplan.solve import solve_batch

    mdp = GridMDP(parse_text("S..\n..G"), gamma=0.9)
    start = np.zeros(mdp.n_states)
    start[1] = bad
    with pytest.raises(MazeplanError, match=rf"^initial_values must be finite numbers: cell \(0, 1\) has {bad}"):
        solver.solve(mdp, initial_values=start)
    with pytest.raises(MazeplanError, match=rf"^initial_values\[1\] must be finite numbers: cell \(0, 1\) has {bad}"):
        solve_batch(mdp, gammas=[0.9, 0.5], solver=solver, initial_values=np.stack([np.zeros(mdp.n_states), start]))


def test_a_solution_with_unreachable_cells_is_a_valid_start() -> None:
    from mazeplan import parse_text

    mdp = GridMDP(parse_text("S.#.\n..#G\n####"), gamma=1.0)  # the left-hand cells cannot reach the goal
    first = ValueIteration().solve(mdp)
    assert np.isinf(first.values).any()
    again = ValueIteration().solve(mdp, initial_values=first.values)
    np.testing.assert_array_equal(again.values, first.values)


def test_a_start_policy_that_may_fall_into_a_state_with_no_proper_policy_is_replaced() -> None:
    """State 0's given action ends at the terminal state 2 or in the trap 3 (no proper policy: it loses 1 a
    step for ever), half each; state 1's leads to 0. Both reach the terminal state with positive probability, so
    the start was kept, and evaluating it took the trap's -inf into the values (NaN). The optimum by hand:
    state 1 goes to the terminal state (-1), state 0 to state 1 (-1 - 1 = -2)."""
    from mazeplan.mdp.compact import CompactMDP

    rows = [[(2, .5), (3, .5)], [(1, 1.)], [(2, 1.)], [(0, 1.)], [(2, 1.)], [(2, 1.)], [(3, 1.)], [(3, 1.)]]
    indptr = np.cumsum([0] + [len(r) for r in rows])
    succ = np.array([t for r in rows for t, _ in r])
    prob = np.array([p for r in rows for _, p in r])
    reward = np.array([[10.0, -1.0], [-1.0, -1.0], [0.0, 0.0], [-1.0, -1.0]])
    mdp = CompactMDP(indptr, succ, prob, reward, np.array([False, False, True, False]), 1.0)
    sol = PolicyIteration.fast().solve(mdp, initial_policy=np.array([0, 1, 0, 0]))
    np.testing.assert_array_equal(sol.values, [-2.0, -1.0, 0.0, -np.inf])
    np.testing.assert_array_equal(sol.policy[:2], [1, 0])
