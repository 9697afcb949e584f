"""Both cores: the same values and policies on one thread and on two (splits of the improvement,
tiles of a batch on threads each)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings

from mazeplan import GridMDP, ModifiedPolicyIteration, PolicyIteration, RewardPolicy, ValueIteration
from mazeplan.solve import batch, solve_batch
from mazeplan.solve._engine import columns as cl
from mazeplan.solve._engine import threads as engine_threads

from ..strategies import grid_mdps

SOLVERS = [PolicyIteration.fast(theta=1e-9), PolicyIteration(theta=1e-9), ValueIteration(theta=1e-9),
           ModifiedPolicyIteration(theta=1e-9)]


def _on(threads: int, run):  # type: ignore[no-untyped-def]
    """``run()`` with ``threads`` threads, every improvement split and one column per tile."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(engine_threads, "count", lambda: threads)
        mp.setattr(cl, "SPLIT_MIN", 1)
        mp.setattr(batch, "TILE", 1)
        return run()


@settings(max_examples=25, deadline=None)
@given(grid_mdps(max_side=8))
def test_one_and_two_threads_agree_exactly(mdp: GridMDP) -> None:
    for solver in SOLVERS:
        one, two = (_on(n, lambda solver=solver: solver.solve(mdp)) for n in (1, 2))
        np.testing.assert_array_equal(one.values, two.values)
        np.testing.assert_array_equal(one.policy, two.policy)
        assert (one.iterations, one.sweeps) == (two.iterations, two.sweeps)


def test_batch_tiles_on_threads_agree_exactly() -> None:
    from mazeplan.bench.cases import Case

    mdp = Case(20, "oil", 0.95, 1e-9, slip=0.3).mdp()
    rewards = [RewardPolicy(step=-1.0, goal=g, penalty={"oil": -o}) for g, o in ((50, 1), (200, 5), (100, 0))]
    for solver in SOLVERS:
        one, two = (_on(n, lambda solver=solver: solve_batch(mdp, rewards, [0.9, 0.95, 0.99], solver))
                    for n in (1, 2))
        for a, b in zip(one, two):
            np.testing.assert_array_equal(a.values, b.values)
            np.testing.assert_array_equal(a.policy, b.policy)


def test_a_failing_tile_raises_on_the_calling_thread() -> None:
    def boom() -> int:
        raise ValueError("tile 2")

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(engine_threads, "count", lambda: 2)
        with pytest.raises(ValueError, match="tile 2"):
            engine_threads.run([lambda: 1, boom, lambda: 3])


def test_worker_threads_see_what_the_caller_declared_to_the_kernel_choice(monkeypatch: pytest.MonkeyPatch) -> None:
    """A batch's tiles run on threads; the work the caller declared (a study's budget) must hold there too, or a
    study's solves fall back to the numpy twins on every thread but the caller's."""
    from mazeplan._kernels import expected_solves, expecting

    monkeypatch.setattr(engine_threads, "count", lambda: 2)
    with expecting(500):
        seen = engine_threads.run([expected_solves, expected_solves, expected_solves])
    assert seen == [500, 500, 500]
    assert engine_threads.run([expected_solves, expected_solves]) == [1, 1]
