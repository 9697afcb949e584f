"""Every solver meets the solver contract (mazeplan.testing.check_solver)."""

from __future__ import annotations

import pytest

from mazeplan import ModifiedPolicyIteration, PolicyIteration, ValueIteration
from mazeplan.mdp.protocol import MDPLike
from mazeplan.solve._engine.prepare import as_compact
from mazeplan.testing import check_solver, generated_mdps

SOLVERS = [PolicyIteration(), PolicyIteration.fast(), PolicyIteration(evaluation="iterative", order="goal"),
           PolicyIteration(evaluation="exact"), ValueIteration(), ValueIteration(order="index"),
           ModifiedPolicyIteration(), ModifiedPolicyIteration(order="index")]


@pytest.mark.parametrize("solver", SOLVERS, ids=lambda s: f"{s.name}-{s.order}")
def test_every_solver_meets_the_contract(solver) -> None:
    check_solver(solver)


def test_a_broken_solver_is_caught() -> None:
    """A solver that stops after one sweep, without saying so, fails the check."""
    from dataclasses import dataclass

    from mazeplan.solve.solution import Solution

    @dataclass(frozen=True)
    class Hasty(ValueIteration):
        def solve(self, mdp, initial_policy=None, initial_values=None) -> Solution:  # type: ignore[override]
            return ValueIteration(theta=1.0, order=self.order).solve(mdp)

    with pytest.raises(AssertionError, match="from the optimal ones|its policy"):
        check_solver(Hasty())


def test_mdp_like_is_the_compact_protocol() -> None:
    mdp = next(generated_mdps(1))
    for model in (mdp, mdp.compact(), mdp.to_tabular()):
        assert isinstance(model, MDPLike)
        assert as_compact(model).n_states == mdp.n_states
