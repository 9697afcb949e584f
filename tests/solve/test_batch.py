"""solve_batch: K design points in one call equal K separate solves."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from mazeplan import GridMDP, MazeplanError, ModifiedPolicyIteration, PolicyIteration, RewardPolicy, ValueIteration
from mazeplan.solve import solve_batch
from mazeplan.solve.batch import TILE

from .strategies import grid_mdps

SOLVERS = [ValueIteration(theta=1e-9), ModifiedPolicyIteration(theta=1e-9), PolicyIteration(theta=1e-9, order="goal"),
           PolicyIteration(evaluation="exact", order="goal"), PolicyIteration(theta=1e-9)]


def _points(seed: int, k: int) -> tuple[list[RewardPolicy], list[float]]:
    rng = np.random.default_rng(seed)
    rewards = [RewardPolicy(step=-1.0, goal=float(rng.choice([0.0, 100.0, 200.0])), wall_bump=-1.0,
                            penalty={"speed_bump": float(-rng.integers(0, 10)), "oil": float(-rng.integers(0, 5))})
               for _ in range(k)]
    gammas = [float(rng.choice([0.9, 0.95, 1.0])) for _ in range(k)]
    return rewards, gammas


@settings(max_examples=30, deadline=None)
@given(grid_mdps(), st.sampled_from(range(len(SOLVERS))), st.integers(1, 2 * TILE + 1), st.integers(0, 999))
def test_batch_equals_separate_solves_from_the_same_start(mdp: GridMDP, which: int, k: int, seed: int) -> None:
    """Same proper start policy: every column does the same arithmetic as its own solve, across tiles. (An improper
    start is mended with the goal-directed policy, which a deterministic batch takes from its first column.)"""
    solver = SOLVERS[which]
    rewards, gammas = _points(seed, k)
    start = PolicyIteration(evaluation="exact", order="goal").solve(mdp.compact(rewards[0], 1.0)).policy
    batch = solve_batch(mdp, rewards, gammas, solver, initial_policy=start)
    for sol, r, g in zip(batch, rewards, gammas):
        alone = solver.solve(mdp.compact(r, g), initial_policy=start)
        fin = np.isfinite(alone.values)
        assert (np.isfinite(sol.values) == fin).all()
        np.testing.assert_allclose(sol.values[fin], alone.values[fin], rtol=1e-12, atol=1e-9)
        assert (sol.policy == alone.policy).all()
        assert sol.converged == alone.converged and sol.iterations == alone.iterations


@settings(max_examples=20, deadline=None)
@given(grid_mdps(), st.sampled_from(range(len(SOLVERS))), st.integers(1, TILE + 1), st.integers(0, 999))
def test_stochastic_batch_columns_start_as_their_own_solves(mdp: GridMDP, which: int, k: int, seed: int) -> None:
    """No start given, a stochastic MDP: each column gets its own goal-directed start, as alone."""
    assume(mdp.is_stochastic)
    solver = SOLVERS[which]
    rewards, gammas = _points(seed, k)
    for sol, r, g in zip(solve_batch(mdp, rewards, gammas, solver), rewards, gammas):
        alone = solver.solve(mdp.compact(r, g))
        assert sol.iterations == alone.iterations and (sol.policy == alone.policy).all()
        fin = np.isfinite(alone.values)
        np.testing.assert_allclose(sol.values[fin], alone.values[fin], rtol=1e-12, atol=1e-9)


@settings(max_examples=20, deadline=None)
@given(grid_mdps(), st.integers(1, 4), st.integers(0, 999))
def test_batch_values_equal_exact_solves(mdp: GridMDP, k: int, seed: int) -> None:
    rewards, gammas = _points(seed, k)
    for sol, r, g in zip(solve_batch(mdp, rewards, gammas, ValueIteration(theta=1e-10)), rewards, gammas):
        exact = PolicyIteration(evaluation="exact", order="goal").solve(mdp.compact(r, g))
        fin = np.isfinite(exact.values)
        bound = 1e-6 if g == 1.0 else 50 * 1e-10 / (1 - g)
        np.testing.assert_allclose(sol.values[fin], exact.values[fin], atol=max(bound, 1e-6))


def test_batch_defaults_and_errors() -> None:
    from mazeplan import parse_text

    mdp = GridMDP(parse_text("S.b\n..G"), gamma=0.9)
    [one] = solve_batch(mdp)
    np.testing.assert_allclose(one.values, ValueIteration().solve(mdp).values)
    assert len(solve_batch(mdp, gammas=[0.5, 0.9, 1.0])) == 3
    with pytest.raises(MazeplanError, match="gammas"):
        solve_batch(mdp, [RewardPolicy()] * 2, gammas=[0.5, 0.9, 0.99])
    with pytest.raises(MazeplanError, match="shape"):
        solve_batch(mdp, [np.zeros((2, 2))])
    with pytest.raises(MazeplanError, match="initial_values"):
        solve_batch(mdp, initial_values=np.zeros(3))


def test_gammas_take_numpy_scalars_and_refuse_strings() -> None:
    """Issue 20 section 4: np.float32(0.9) was a TypeError, "0.9" said "got 0"."""
    from mazeplan import Dynamics, parse_text

    mdp = GridMDP(parse_text("S..G"), RewardPolicy(step=-1.0, goal=0.0), Dynamics.deterministic(), 0.5)
    for g in (np.float32(0.5), np.float64(0.5), np.array(0.5), [np.float32(0.5)]):
        (sol,) = solve_batch(mdp, [RewardPolicy(step=-1.0, goal=0.0)], gammas=g)
        assert sol.values[mdp.start_state] == pytest.approx(-1.75)  # -1 - 0.5 - 0.25: three steps at gamma 0.5
    with pytest.raises(MazeplanError, match=r"gammas must be a number or a sequence of numbers, got '0\.9' \(str\)"):
        solve_batch(mdp, [RewardPolicy()], gammas="0.9")
    with pytest.raises(MazeplanError, match=r"gamma must be a number in \(0, 1\], got '0\.9' \(str\)"):
        solve_batch(mdp, [RewardPolicy()], gammas=["0.9"])
