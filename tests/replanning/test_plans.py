"""Replanning a plan: what the returned plan keeps, a refused change, and the tolerance of the region solves."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from mazeplan import MazeplanError, Plan, PolicyIteration, ValueIteration, parse_text, plan
from mazeplan.replanning import ReplannedPlan, Replanner, replan, replanner_of
from mazeplan.solve import Solution


def test_a_refused_replan_leaves_the_plan_and_its_replanner_as_they_were() -> None:
    p1 = plan(parse_text("S.#..\n..#..\n....G"), gamma=1.0)
    p2, _ = replan(p1, {(0, 1): "oil"})
    before = p2.replanner
    value, version, solution = p2.value_at_start, before.version, before.solution
    with pytest.raises(MazeplanError, match=r"goal \(2, 4\) cannot be reached from the start \(0, 0\)"):
        replan(p2, {(2, 2): "wall", (2, 1): "wall", (2, 0): "wall"})
    assert p2.replanner is before and before.version == version and before.solution is solution
    assert before.value_at((0, 0)) == value == 200 - 6  # 6 steps, round the oil
    assert before.store.maze() == p2.mdp.maze
    p3, _ = replan(p2, {(2, 0): "wall"})  # the kept replanner goes on from the old maze
    assert p3.replanner is before and p3.value_at_start == plan(p3.mdp.maze, gamma=1.0).value_at_start == 194
    with pytest.raises(MazeplanError, match="nothing to undo"):
        Replanner(p1.mdp, p1.solution).undo()


def test_a_replanned_plan_is_a_plan_that_keeps_its_replanner() -> None:
    fresh = plan(parse_text("S...\n....\n...G"), gamma=1.0)
    assert not isinstance(fresh, ReplannedPlan)
    p1, _ = replan(fresh, {(0, 1): "wall"})
    p2, _ = replan(p1, {(1, 1): "wall"})
    assert isinstance(p1, Plan) and p2.replanner is p1.replanner and p2.solver is fresh.solver
    assert p2.value_at_start == 200 - 5  # down 2, right 3: round the walls


class _Wrapped:
    """A user's solver (not one of mazeplan's), with an attribute ``theta`` that means something else."""

    name = "wrapped"
    theta = 0.5

    def solve(self, mdp: Any, initial_policy: np.ndarray | None = None,
              initial_values: np.ndarray | None = None) -> Solution:
        return PolicyIteration.fast().solve(mdp, initial_policy, initial_values)


@pytest.mark.parametrize(("solver", "given", "expected"), [
    (None, None, 1e-6),  # plan()'s default, PolicyIteration.fast()
    (PolicyIteration(theta=1e-3), None, 1e-3),
    (ValueIteration(theta=1e-8), None, 1e-8),
    (_Wrapped(), None, 1e-6),  # not a mazeplan solver: its theta is not read
    (_Wrapped(), 1e-9, 1e-9),
])
def test_the_region_solves_stop_at_the_plans_solvers_tolerance_or_the_one_given(solver: Any, given: float | None,
                                                                                expected: float) -> None:
    before = plan(parse_text("S...\n....\n...G"), gamma=1.0, solver=solver)
    assert replanner_of(before, given).solver.theta == expected
    after, _ = replan(before, {(0, 1): "wall", (1, 1): "wall"}, theta=given)
    assert after.replanner.solver.theta == expected and after.value_at_start == pytest.approx(200 - 5, abs=1e-6)
